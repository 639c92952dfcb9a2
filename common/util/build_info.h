#pragma once

#include <string>

namespace murmur::util {

/// murmur's version (the CMake project's).
const char* buildVersion();
/// The git commit the binaries were built from (12 hex digits, "-dirty" with uncommitted
/// changes; "unknown" outside a git checkout).
const char* buildCommit();
/// "<program> <version> (commit <commit>)": what every executable's --version prints.
std::string versionLine(const std::string& program);

}  // namespace murmur::util
