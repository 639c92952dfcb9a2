#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace murmur::testing {

/// A fresh temporary directory, removed with everything in it at destruction.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "murmur-sec-XXXXXX").string();
    if (::mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Runs deploy/security/make-certs with `args` (output to `log`); true on exit status 0.
inline bool runMakeCerts(const std::string& args, const std::filesystem::path& log) {
  const std::string command = std::string("'") + MURMUR_SOURCE_DIR + "/deploy/security/make-certs' " + args + " > '" +
                              log.string() + "' 2>&1";
  return std::system(command.c_str()) == 0;
}

}  // namespace murmur::testing
