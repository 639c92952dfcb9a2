#pragma once

#include <string>
#include <vector>

namespace murmur::netns {

/// What a finished command left behind.
struct CommandResult {
  int exit_code = -1;  ///< exit status; -1 if it could not run or was killed
  std::string output;  ///< stdout and stderr together
  bool ok() const { return exit_code == 0; }
};

/// Runs argv (argv[0] looked up on PATH, no shell) to completion, feeding it `input` on stdin.
CommandResult runCommand(const std::vector<std::string>& argv, const std::string& input = "");

/// Full path of executable `name` on PATH or in /usr/sbin, /sbin ("" if not found).
std::string findExecutable(const std::string& name);

/// The argv as one line, for messages.
std::string describeCommand(const std::vector<std::string>& argv);

}  // namespace murmur::netns
