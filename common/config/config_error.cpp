#include "common/config/config_error.h"

namespace murmur::config {
namespace {

std::string describe(const std::vector<Issues::Issue>& issues) {
  std::string text = issues.size() == 1 ? "invalid configuration:" : "invalid configuration (" + std::to_string(issues.size()) + " problems):";
  for (const Issues::Issue& issue : issues) text += "\n  " + issue.key + ": " + issue.reason;
  return text;
}

}  // namespace

ConfigError::ConfigError(const std::vector<Issues::Issue>& issues) : std::runtime_error(describe(issues)) {}

}  // namespace murmur::config
