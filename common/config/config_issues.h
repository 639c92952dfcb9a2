#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace murmur::config {

/// Validation failures of a config struct, each with the offending key (relative to the
/// struct) and the reason in words. Header-only and dependency-free so that pure cores can
/// validate their own Config without knowing about YAML. Not thread-safe.
class Issues {
 public:
  struct Issue {
    std::string key;     ///< key path relative to the struct being validated, e.g. "noise.sigma_m"
    std::string reason;  ///< e.g. "must be > 0, got -1"
  };

  /// Records an issue for `key` unless `ok`.
  void check(bool ok, std::string_view key, std::string_view reason) {
    if (!ok) add(key, reason);
  }
  /// Records an issue unconditionally.
  void add(std::string_view key, std::string_view reason) {
    issues_.push_back({prefix_ + std::string(key), std::string(reason)});
  }
  /// Runs `validate` of a nested struct with its issues prefixed by `key`.
  template <class T>
  void nested(std::string_view key, const T& value) {
    const std::string saved = prefix_;
    prefix_ += std::string(key) + ".";
    value.validate(*this);
    prefix_ = saved;
  }

  bool empty() const { return issues_.empty(); }
  const std::vector<Issue>& all() const { return issues_; }

 private:
  std::string prefix_;
  std::vector<Issue> issues_;
};

}  // namespace murmur::config
