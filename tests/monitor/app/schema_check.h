#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace murmur::monitor::testing {

/// A small JSON Schema checker for the subset the monitor's schemas use: type (one or a list),
/// required, properties, additionalProperties (a schema) and local $ref. Returns the problems,
/// each with its JSON path; empty when the document conforms.
class SchemaCheck {
 public:
  explicit SchemaCheck(nlohmann::json schema) : root_(std::move(schema)) {}

  std::vector<std::string> problems(const nlohmann::json& doc) {
    problems_.clear();
    check(root_, doc, "$");
    return problems_;
  }

 private:
  static bool hasType(const nlohmann::json& v, const std::string& type) {
    if (type == "object") return v.is_object();
    if (type == "array") return v.is_array();
    if (type == "string") return v.is_string();
    if (type == "integer") return v.is_number_integer();
    if (type == "number") return v.is_number();
    if (type == "boolean") return v.is_boolean();
    if (type == "null") return v.is_null();
    return false;
  }

  const nlohmann::json& resolve(const nlohmann::json& schema) const {
    if (!schema.contains("$ref")) return schema;
    const std::string ref = schema["$ref"].get<std::string>();  // "#/$defs/name"
    return root_["$defs"][ref.substr(ref.rfind('/') + 1)];
  }

  void check(const nlohmann::json& raw_schema, const nlohmann::json& v, const std::string& path) {
    const nlohmann::json& schema = resolve(raw_schema);
    if (schema.contains("type")) {
      bool ok = false;
      if (schema["type"].is_string()) ok = hasType(v, schema["type"].get<std::string>());
      else for (const auto& t : schema["type"]) ok = ok || hasType(v, t.get<std::string>());
      if (!ok) {
        problems_.push_back(path + ": type " + schema["type"].dump() + " expected, got " + v.dump().substr(0, 60));
        return;
      }
    }
    if (!v.is_object()) return;
    if (schema.contains("required"))
      for (const auto& key : schema["required"])
        if (!v.contains(key.get<std::string>())) problems_.push_back(path + ": missing " + key.get<std::string>());
    for (const auto& [key, value] : v.items()) {
      if (schema.contains("properties") && schema["properties"].contains(key)) check(schema["properties"][key], value, path + "." + key);
      else if (schema.contains("additionalProperties") && schema["additionalProperties"].is_object())
        check(schema["additionalProperties"], value, path + "." + key);
    }
  }

  nlohmann::json root_;
  std::vector<std::string> problems_;
};

}  // namespace murmur::monitor::testing
