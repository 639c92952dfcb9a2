#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "common/config/config_issues.h"

namespace murmur::config {

/// Thrown at start-up when a config file or override is unusable. `what()` lists every
/// problem, one per line, each with the key's full path and the reason.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::vector<Issues::Issue>& issues);
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace murmur::config
