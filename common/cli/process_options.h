#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/config/scenario_document.h"

namespace murmur::cli {

/// Command-line options every murmur process shares.
struct ProcessOptions {
  std::string scenario_path;            ///< scenario YAML ("" = all defaults)
  std::vector<std::string> overrides;   ///< "--set key.path=value", applied after the file
  std::string run_dir;                  ///< where logs, CSVs and summaries go ("" = nowhere)
  std::string log_level = "info";
  bool check_only = false;              ///< validate the scenario, print the effective config, exit
};

/// Adds --scenario, --set, --run-dir, --log-level and --check to `app`.
void addProcessOptions(CLI::App& app, ProcessOptions& options);

/// Loads the scenario named by the options (throws config::ConfigError).
config::ScenarioDocument loadScenario(const ProcessOptions& options);

/// Writes `text` to `path` atomically (write a temporary file, then rename). Throws
/// std::runtime_error naming the file on failure.
void writeFileAtomically(const std::string& path, const std::string& text);

/// Writes pretty-printed JSON atomically.
void writeJson(const std::string& path, const nlohmann::json& value);

}  // namespace murmur::cli
