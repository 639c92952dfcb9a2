#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

namespace murmur::testing {

/// What the MCAP format's reference reader and Foxglove's IDL decoder find in the recording at
/// `path` (tests/common/read_mcap.cjs, run with node; its JSON). Adds a test failure and returns
/// null when node or its packages (installed into the build folder by `bash deploy/murmur.sh
/// test`) are missing or the reader fails.
inline nlohmann::json readMcapWithReference(const std::filesystem::path& path) {
  const std::string modules = std::string(MURMUR_BINARY_DIR) + "/node/node_modules";
  for (const char* package : {"@mcap/core", "@foxglove/omgidl-parser", "@foxglove/omgidl-serialization"})
    if (!std::filesystem::exists(modules + "/" + package)) {
      ADD_FAILURE() << package << " is not installed in " << modules << " (bash deploy/murmur.sh test installs it)";
      return {};
    }
  const std::string cmd = "NODE_PATH='" + modules + "' node '" + std::string(MURMUR_SOURCE_DIR) +
                          "/tests/common/read_mcap.cjs' '" + path.string() + "'";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  char buf[4096];
  while (pipe && std::fgets(buf, sizeof buf, pipe.get())) out += buf;
  if (out.empty()) {
    ADD_FAILURE() << "the reference reader printed nothing on " << path << " (see its error above)";
    return {};
  }
  return nlohmann::json::parse(out);
}

}  // namespace murmur::testing
