#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "deploy/launcher/launch_config.h"
#include "deploy/launcher/namespace_forward.h"
#include "deploy/launcher/netns_session.h"
#include "deploy/launcher/process_supervisor.h"

namespace murmur::launch {

/// Command-line options of murmur_launch.
struct LauncherOptions {
  std::string scenario_path;
  std::vector<std::string> overrides;
  std::string runs_dir = "runs";
  std::string run_dir;       ///< explicit run folder (default: <runs_dir>/<time>-<scenario>)
  int domain_base = -1;      ///< SIM = base, TEAM = base + 1 (-1: from the scenario)
  std::string bin_dir;       ///< where world_sim, robot_agent and monitor are
  std::string log_level = "info";
  /// Validate the scenario in every process, print the launcher's effective configuration on
  /// stdout and exit, starting nothing (the processes' checks run in a temporary folder
  /// unless run_dir is given).
  bool check_only = false;
};

/// Exit codes of a run.
enum class RunStatus : int { kOk = 0, kWorldSimFailed = 1, kRobotDied = 2, kMonitorFailed = 3, kBadScenario = 4, kNetworkFailed = 5, kInterrupted = 130 };

/// Starts world_sim, the robots and the monitor of one scenario, supervises them and writes
/// the run folder (scenario copy, one log per process, summary.json).
/// Overrides that set the robots' geofence to the bounds of `world` (paths resolved) when the
/// scenario gives none; empty when it gives one. Throws scene::WorldLoadError.
std::vector<std::string> defaultGeofence(const scene::WorldConfig& world, const PlanningFenceKeys& planning);

class Launcher {
 public:
  explicit Launcher(LauncherOptions options);
  /// Runs the scenario to its end (or only checks it, LauncherOptions::check_only); returns
  /// the run's status.
  RunStatus run();
  const std::string& runDir() const { return run_dir_; }

 private:
  void prepare();
  bool checkScenario();
  RunStatus checkOnly();
  /// Where prepare()'s messages go: stdout, or stderr when stdout carries the configuration.
  std::ostream& notes() const;
  std::vector<ProcessSpec> plan() const;
  RunStatus supervise();
  RunStatus startAndSupervise();
  /// Netns mode: makes the dashboard's port reachable from this namespace and prints its URL.
  void forwardDashboard();
  void writeSummary(RunStatus status, double wall_s);
  std::vector<std::string> commonArgs() const;
  void say(const std::string& text) { supervisor_.announce("[launch] " + text); }

  LauncherOptions options_;
  LaunchConfig config_;
  std::string run_dir_;
  std::string scenario_copy_;
  int dashboard_port_ = 8088;  // monitor.dashboard.port of the scenario (0 = off)
  std::string monitor_terminal_mode_ = "auto";  // monitor.terminal.mode of the scenario
  ProcessSupervisor supervisor_;
  nlohmann::json deaths_ = nlohmann::json::array();
  std::unique_ptr<NetnsSession> netns_;  ///< set in netns mode
  std::unique_ptr<NamespaceForward> dashboard_forward_;  ///< netns mode: the dashboard's port, reachable here
  double processes_start_ = 0.0;
};

}  // namespace murmur::launch
