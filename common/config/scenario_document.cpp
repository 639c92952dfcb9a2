#include "common/config/scenario_document.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace murmur::config {

const std::set<std::string>& knownSections() {
  static const std::set<std::string> sections = {
      "name",  "description", "duration_s", "team",    "dds",     "clock",      "world",   "sensor",
      "robot", "mapping",     "planning",   "monitor", "network", "experiment", "security", "launch", "sim", "base_dir"};
  return sections;
}

namespace {

YAML::Node parseOrThrow(const std::string& text, const std::string& source) {
  try {
    YAML::Node root = YAML::Load(text);
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    if (!root.IsMap()) throw ConfigError(source + ": a scenario must be a mapping of sections");
    return root;
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                      std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

}  // namespace

ScenarioDocument ScenarioDocument::loadFile(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open scenario file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                      std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(path + ": a scenario must be a mapping of sections");
  if (!root["base_dir"]) {
    std::error_code ec;
    const std::filesystem::path dir = std::filesystem::absolute(std::filesystem::path(path), ec).parent_path();
    root["base_dir"] = dir.string();
  }
  ScenarioDocument doc(root, path);
  for (const std::string& o : overrides) doc.applyOverride(o);
  return doc;
}

std::string ScenarioDocument::baseDir() const {
  const YAML::Node base = root_["base_dir"];
  return base && base.IsScalar() ? base.Scalar() : "";
}

std::string ScenarioDocument::resolvePath(const std::string& written) const {
  std::string path = written;
  if (path.rfind("${", 0) == 0) {
    const std::size_t close = path.find('}');
    if (close == std::string::npos) throw ConfigError("path '" + written + "': '${' without a closing '}'");
    const std::string name = path.substr(2, close - 2);
    const char* value = std::getenv(name.c_str());
    if (value == nullptr || *value == '\0')
      throw ConfigError("path '" + written + "' starts with ${" + name + "}, which is not set: set " + name +
                        " to the folder it stands for");
    path = std::string(value) + path.substr(close + 1);
  }
  if (path.empty() || std::filesystem::path(path).is_absolute() || baseDir().empty()) return path;
  return (std::filesystem::path(baseDir()) / path).lexically_normal().string();
}

ScenarioDocument ScenarioDocument::parse(const std::string& yaml_text, const std::vector<std::string>& overrides) {
  ScenarioDocument doc(parseOrThrow(yaml_text, "<text>"), "<text>");
  for (const std::string& o : overrides) doc.applyOverride(o);
  return doc;
}

void ScenarioDocument::applyOverride(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("override '" + assignment + "': expected key.path=value");
  const std::string path = assignment.substr(0, eq);
  const std::string value_text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("override '" + assignment + "': bad value: " + e.what());
  }
  std::vector<std::string> keys;
  for (std::size_t start = 0;;) {
    const auto dot = path.find('.', start);
    keys.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (std::any_of(keys.begin(), keys.end(), [](const std::string& k) { return k.empty(); }))
    throw ConfigError("override '" + assignment + "': empty key in path");
  // yaml-cpp nodes are handles: walk down, creating maps as needed.
  std::vector<YAML::Node> chain{root_};
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node next = chain.back()[keys[i]];
    if (!next.IsDefined() || next.IsNull()) {
      chain.back()[keys[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[keys[i]];
    }
    if (!next.IsMap()) throw ConfigError("override '" + assignment + "': " + keys[i] + " is not a section");
    chain.push_back(next);
  }
  chain.back()[keys.back()] = value;
}

void ScenarioDocument::reportUnknownSections(Issues& issues) const {
  std::string known;
  for (const std::string& s : knownSections()) known += (known.empty() ? "" : ", ") + s;
  for (const auto& entry : root_) {
    // A complex ("? [a, b]") or empty key is no section name (found by fuzzing: as<string> threw).
    if (!entry.first.IsScalar()) {
      issues.add("(root)", "section names must be plain words, got a " +
                               std::string(entry.first.IsNull() ? "empty" : entry.first.IsMap() ? "mapping" : "sequence") + " key");
      continue;
    }
    const std::string& key = entry.first.Scalar();
    if (!knownSections().count(key)) issues.add(key, "unknown section (known sections: " + known + ")");
  }
}

YAML::Node ScenarioDocument::ownSections(const std::set<std::string>& own_keys) const {
  // Sections owned by another process are theirs to check; unknown ones were reported.
  YAML::Node own(YAML::NodeType::Map);
  for (const auto& entry : root_) {
    if (!entry.first.IsScalar()) continue;  // reported by reportUnknownSections
    const std::string& key = entry.first.Scalar();
    if (own_keys.count(key)) own[key] = entry.second;
  }
  return own;
}

std::vector<Issues::Issue> ScenarioDocument::dedupe(const std::vector<Issues::Issue>& issues) {
  std::vector<Issues::Issue> out;
  for (const Issues::Issue& issue : issues) {
    const bool seen = std::any_of(out.begin(), out.end(), [&](const Issues::Issue& o) {
      return o.key == issue.key && o.reason == issue.reason;
    });
    if (!seen) out.push_back(issue);
  }
  return out;
}

std::string ScenarioDocument::text() const {
  YAML::Emitter out;
  out << root_;
  return out.c_str();
}

}  // namespace murmur::config
