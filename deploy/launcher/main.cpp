#include <unistd.h>

#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "deploy/launcher/launcher.h"
#include "common/util/build_info.h"

int main(int argc, char** argv) {
  using namespace murmur;
  CLI::App app{"murmur_launch: runs world_sim, N robot_agent processes and the monitor of one scenario"};
  app.set_version_flag("--version", util::versionLine("murmur_launch"));
  launch::LauncherOptions options;
  app.add_option("--scenario,-s", options.scenario_path, "Scenario YAML (default: built-in defaults)")->check(CLI::ExistingFile);
  app.add_option("--set", options.overrides, "Override a scenario key, e.g. --set team.robots=5 (repeatable)");
  app.add_option("--runs-dir", options.runs_dir, "Parent folder of run folders")->capture_default_str();
  app.add_option("--run-dir", options.run_dir, "Exact run folder (default: <runs-dir>/<time>-<scenario>)");
  app.add_option("--domain-base", options.domain_base, "SIM domain id; TEAM uses the next one (default: from the scenario)")
      ->check(CLI::Range(0, 231));
  app.add_option("--bin-dir", options.bin_dir, "Folder with world_sim, robot_agent and monitor (default: beside this program)");
  app.add_option("--log-level", options.log_level, "Log level of every process")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  app.add_flag("--check", options.check_only,
               "Validate the scenario in world_sim, a robot and the monitor, print the launcher's effective "
               "configuration and exit (starts nothing)");
  CLI11_PARSE(app, argc, argv);
  if (options.bin_dir.empty()) options.bin_dir = std::filesystem::canonical("/proc/self/exe").parent_path().string();
  launch::Launcher launcher(options);
  return static_cast<int>(launcher.run());
}
