#pragma once

#include <set>
#include <string>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "common/config/config_issues.h"
#include "common/config/field_traits.h"

namespace murmur::config {

/// Maps YAML onto Config structs that list their fields with `visitFields`. Every problem
/// (unknown key, wrong type, failed validate()) is collected with the key's full path, so a
/// user sees all mistakes at once. Missing keys keep the struct's defaults. A struct marked
/// `kPartOfSection` (field_traits.h) reads only its own keys of a section another process owns.
class YamlReader {
 public:
  /// Reads `node` into `value`; issues are recorded under `path` ("" for the document root).
  template <class T>
  static void read(const YAML::Node& node, T& value, Issues& issues, const std::string& path) {
    YamlReader reader(issues);
    reader.readValue(node, value, path);
  }

  /// Visitor entry point used by `visitFields`: reads the member stored under `key`.
  template <class T>
  void operator()(const char* key, T& member) {
    visited_->insert(key);
    const YAML::Node child = (*node_)[key];
    if (child.IsDefined() && !child.IsNull()) readValue(child, member, join(*path_, key));
  }

 private:
  explicit YamlReader(Issues& issues) : issues_(&issues) {}

  static std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
  static std::string typeOf(const YAML::Node& node);

  void add(const std::string& path, const std::string& reason) { issues_->add(path.empty() ? "<root>" : path, reason); }

  template <class T>
  void readValue(const YAML::Node& node, T& value, const std::string& path) {
    if constexpr (detail::HasVisitFields<T, YamlReader>::value) {
      readStruct(node, value, path);
    } else if constexpr (detail::IsVector<T>::value) {
      if (!node.IsSequence()) return add(path, "expected a list, got " + typeOf(node));
      T out;
      out.resize(node.size());
      for (std::size_t i = 0; i < node.size(); ++i) readValue(node[i], out[i], path + "[" + std::to_string(i) + "]");
      value = std::move(out);
    } else if constexpr (detail::IsEigenVector<T>::value) {
      if (!node.IsSequence() || node.size() != static_cast<std::size_t>(T::RowsAtCompileTime))
        return add(path, "expected a list of " + std::to_string(T::RowsAtCompileTime) + " numbers");
      for (int i = 0; i < T::RowsAtCompileTime; ++i) readScalar(node[static_cast<std::size_t>(i)], value[i], path);
    } else if constexpr (std::is_enum_v<T>) {
      readEnum(node, value, path);
    } else {
      readScalar(node, value, path);
    }
  }

  template <class T>
  void readStruct(const YAML::Node& node, T& value, const std::string& path) {
    if (!node.IsMap()) return add(path, "expected a mapping of keys, got " + typeOf(node));
    std::set<std::string> visited;
    const YAML::Node* saved_node = node_;
    const std::string* saved_path = path_;
    std::set<std::string>* saved_visited = visited_;
    node_ = &node;
    path_ = &path;
    visited_ = &visited;
    value.visitFields(*this);
    node_ = saved_node;
    path_ = saved_path;
    visited_ = saved_visited;
    for (const auto& entry : node) {
      if (!entry.first.IsScalar()) {  // "? [a, b]: x" or "~: x" (found by fuzzing: as<string> threw)
        add(path, "keys must be plain words, got a " + typeOf(entry.first) + " key");
        continue;
      }
      const std::string& key = entry.first.Scalar();
      if (detail::IsPartOfSection<T>::value) continue;  // the section's owner checks the keys not listed here
      if (!visited.count(key)) add(join(path, key), "unknown key (known keys: " + knownKeys(visited) + ")");
    }
    if constexpr (detail::HasValidate<T, Issues>::value) {
      Issues local;
      value.validate(local);
      for (const Issues::Issue& issue : local.all()) add(join(path, issue.key), issue.reason);
    }
  }

  template <class T>
  void readScalar(const YAML::Node& node, T& value, const std::string& path) {
    if (!node.IsScalar()) return add(path, "expected a single value, got " + typeOf(node));
    try {
      value = node.as<T>();
    } catch (const YAML::Exception&) {
      add(path, "expected " + scalarName<T>() + ", got '" + node.Scalar() + "'");
    }
  }

  template <class E>
  void readEnum(const YAML::Node& node, E& value, const std::string& path) {
    const auto table = detail::enumTable<E>();
    if (node.IsScalar()) {
      for (const auto& [candidate, name] : table) {
        if (node.Scalar() == name) {
          value = candidate;
          return;
        }
      }
    }
    std::string names;
    for (const auto& entry : table) names += (names.empty() ? "" : ", ") + std::string(entry.second);
    add(path, "expected one of " + names + ", got '" + (node.IsScalar() ? node.Scalar() : typeOf(node)) + "'");
  }

  template <class T>
  static std::string scalarName() {
    if constexpr (std::is_same_v<T, bool>) return "true or false";
    else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) return "a non-negative integer";
    else if constexpr (std::is_integral_v<T>) return "an integer";
    else if constexpr (std::is_floating_point_v<T>) return "a number";
    else return "a string";
  }

  static std::string knownKeys(const std::set<std::string>& keys);

  Issues* issues_;
  const YAML::Node* node_ = nullptr;
  const std::string* path_ = nullptr;
  std::set<std::string>* visited_ = nullptr;
};

}  // namespace murmur::config
