#include "common/cli/process_options.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace murmur::cli {

void addProcessOptions(CLI::App& app, ProcessOptions& options) {
  app.add_option("--scenario,-s", options.scenario_path, "Scenario YAML file (default: built-in defaults)")->check(CLI::ExistingFile);
  app.add_option("--set", options.overrides, "Override a scenario key, e.g. --set clock.tick_period_s=0.05 (repeatable)");
  app.add_option("--run-dir", options.run_dir, "Run folder for logs, CSVs and summaries");
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error, critical or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_flag("--check", options.check_only, "Validate the scenario, print the effective configuration and exit");
}

config::ScenarioDocument loadScenario(const ProcessOptions& options) {
  if (options.scenario_path.empty()) return config::ScenarioDocument::parse("{}", options.overrides);
  return config::ScenarioDocument::loadFile(options.scenario_path, options.overrides);
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

void writeJson(const std::string& path, const nlohmann::json& value) { writeFileAtomically(path, value.dump(2) + "\n"); }

}  // namespace murmur::cli
