#pragma once

#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/config/config_error.h"
#include "common/config/yaml_reader.h"
#include "common/config/yaml_writer.h"

namespace murmur::config {

namespace detail {
/// Visitor that records the keys a Config struct lists.
struct KeyCollector {
  std::set<std::string>* keys;
  template <class M>
  void operator()(const char* key, M&) { keys->insert(key); }
};
}  // namespace detail

/// Top-level sections a scenario may hold. Each process reads the sections it owns and
/// leaves the others to their owners; a key outside this list is an error everywhere.
const std::set<std::string>& knownSections();

/// A scenario: the YAML document of one run plus command-line overrides ("a.b.c=value").
class ScenarioDocument {
 public:
  /// Loads a file and applies overrides. Throws ConfigError naming the file, line and key.
  static ScenarioDocument loadFile(const std::string& path, const std::vector<std::string>& overrides = {});
  /// Parses YAML text (used by tests and by processes given no file: all defaults).
  static ScenarioDocument parse(const std::string& yaml_text, const std::vector<std::string>& overrides = {});

  /// Reads the sections `config` lists with visitFields; throws ConfigError listing every
  /// unknown key, wrong type and failed validate() with its full key path.
  template <class T>
  void read(T& config) const {
    Issues issues;
    reportUnknownSections(issues);
    const YAML::Node own = ownSections(fieldKeys(config));
    YamlReader::read(own, config, issues, "");
    if (!issues.empty()) throw ConfigError(dedupe(issues.all()));
  }

  /// The effective configuration of `config` as YAML text.
  template <class T>
  static std::string effective(const T& config) {
    YAML::Emitter out;
    out << YamlWriter::write(config);
    return out.c_str();
  }

  /// Resolves a path written in the scenario: a leading `${NAME}` is the environment variable
  /// NAME (ConfigError naming it when unset or empty); then absolute paths stay, relative ones
  /// are taken from the folder of the scenario file the user gave (kept as `base_dir` in run
  /// copies).
  std::string resolvePath(const std::string& path) const;
  /// Folder relative paths are resolved against ("" = the working directory).
  std::string baseDir() const;

  const YAML::Node& root() const { return root_; }
  const std::string& source() const { return source_; }
  /// The document with overrides applied, as YAML text (copied into run folders).
  std::string text() const;

 private:
  ScenarioDocument(YAML::Node root, std::string source) : root_(std::move(root)), source_(std::move(source)) {}

  void applyOverride(const std::string& assignment);
  void reportUnknownSections(Issues& issues) const;
  YAML::Node ownSections(const std::set<std::string>& own_keys) const;
  static std::vector<Issues::Issue> dedupe(const std::vector<Issues::Issue>& issues);

  template <class T>
  static std::set<std::string> fieldKeys(T& config) {
    std::set<std::string> keys;
    T copy = config;
    detail::KeyCollector collector{&keys};
    copy.visitFields(collector);
    return keys;
  }

  YAML::Node root_;
  std::string source_;
};

}  // namespace murmur::config
