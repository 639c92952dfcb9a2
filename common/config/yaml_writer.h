#pragma once

#include <string>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "common/config/field_traits.h"

namespace murmur::config {

/// Turns a Config struct back into YAML (the effective configuration that is logged at
/// start and copied into the run folder).
class YamlWriter {
 public:
  /// YAML for `value` (a copy is visited, so `value` is untouched).
  template <class T>
  static YAML::Node write(const T& value) {
    T copy = value;
    return toNode(copy);
  }

  /// Visitor entry point used by `visitFields`.
  template <class T>
  void operator()(const char* key, T& member) {
    node_[key] = toNode(member);
  }

 private:
  template <class T>
  static YAML::Node toNode(T& value) {
    if constexpr (detail::HasVisitFields<T, YamlWriter>::value) {
      YamlWriter writer;
      writer.node_ = YAML::Node(YAML::NodeType::Map);
      value.visitFields(writer);
      return writer.node_;
    } else if constexpr (detail::IsVector<T>::value) {
      YAML::Node list(YAML::NodeType::Sequence);
      for (auto& element : value) list.push_back(toNode(element));
      return list;
    } else if constexpr (detail::IsEigenVector<T>::value) {
      YAML::Node list(YAML::NodeType::Sequence);
      list.SetStyle(YAML::EmitterStyle::Flow);
      for (int i = 0; i < T::RowsAtCompileTime; ++i) list.push_back(value[i]);
      return list;
    } else if constexpr (std::is_enum_v<T>) {
      for (const auto& [candidate, name] : detail::enumTable<T>())
        if (candidate == value) return YAML::Node(std::string(name));
      return YAML::Node(static_cast<long long>(value));
    } else {
      return YAML::Node(value);
    }
  }

  YAML::Node node_;
};

}  // namespace murmur::config
