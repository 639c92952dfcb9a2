#pragma once

#include <string>
#include <vector>

namespace murmur::testing {

/// Collects the YAML keys of a Config through visitFields, recursing into nested structs
/// ("mcts.horizon"), so a test can check that every field has a key.
struct KeyCollector {
  std::vector<std::string> keys;
  std::string prefix;
  template <class T>
  void operator()(const char* key, T& value) {
    if constexpr (requires { value.visitFields(*this); }) {
      const std::string saved = prefix;
      prefix += std::string(key) + ".";
      value.visitFields(*this);
      prefix = saved;
    } else {
      keys.push_back(prefix + key);
    }
  }
};

/// The keys of `config`, in visitFields order.
template <class C>
std::vector<std::string> keysOf(C config) {
  KeyCollector collector;
  config.visitFields(collector);
  return collector.keys;
}

}  // namespace murmur::testing
