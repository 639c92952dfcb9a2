#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace murmur::testing {

/// Runs murmur_launch as a child process for integration tests.
class LaunchRunner {
 public:
  /// Starts the launcher with `args` (after the program name); its output goes to `log_path`.
  LaunchRunner(const std::vector<std::string>& args, const std::string& log_path);
  ~LaunchRunner();

  /// Waits for the launcher to exit (at most `timeout_s`, then kills it); returns its exit
  /// status, or -signal if it was killed.
  int wait(double timeout_s);
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
};

/// Reads a JSON file; an empty object when it is missing or unreadable.
nlohmann::json readJson(const std::string& path);

/// The value at a JSON pointer ("/monitor/robots/1/last_telemetry"); null when any part of the
/// path is missing or not an object, so a test asserts on it instead of reading past the end
/// (nlohmann's const operator[] on a missing key is undefined behaviour).
nlohmann::json jsonAt(const nlohmann::json& doc, const std::string& pointer);

/// A fresh empty folder under the build tree's Testing area.
std::string freshDir(const std::string& name);

}  // namespace murmur::testing
