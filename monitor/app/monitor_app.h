#pragma once

#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <spdlog/logger.h>

#include "monitor/app/frame_backlog.h"
#include "monitor/app/live_history.h"
#include "monitor/app/monitor_config.h"
#include "monitor/app/reachable_job.h"
#include "monitor/dashboard/dashboard_server.h"
#include "monitor/dds/monitor_bus.h"
#include "monitor/evaluation/evaluation_grid.h"
#include "monitor/evaluation/exploration_metrics.h"
#include "monitor/team/robot_tracker.h"
#include "monitor/team/team_map_view.h"
#include "monitor/terminal/terminal_view.h"
#include "monitor/traffic/traffic_meter.h"
#include "monitor/traffic/wire_apportion.h"
#include "monitor/traffic/wire_meter.h"

namespace murmur::monitor {

/// One robot's wire bytes: as measured, and apportioned to kinds (cumulative and per simulated second).
struct RobotWire {
  WireTotals measured;
  WireByKind total;
  WireByKind rate;
};

/// The ground station: listens to the team, shows the live view (terminal and dashboard),
/// evaluates every depth frame in the independent grid, measures the coverage of the reachable
/// volume (computed in the background from the world's mesh once every robot's first frame has
/// given its true position) and writes the run outputs (monitor.json, traffic.csv, wire.csv,
/// entropy.csv, coverage.csv, robots.csv, evaluation_grid.bt, dashboard.png, plots). Never publishes.
class MonitorApp {
 public:
  /// Creates the bus and the evaluation grid; `run_dir` empty: no run outputs. Throws on start-up failure.
  MonitorApp(MonitorConfig config, std::string run_dir, std::shared_ptr<spdlog::logger> log);

  /// Runs until the final tick has been seen and the frame backlog evaluated (plus a short
  /// drain) or a stop request, then writes the run outputs when there is a run folder.
  void run();
  /// monitor.json: totals per robot and topic, the last telemetry of each robot, the
  /// exploration summary and the run "summary" (docs/monitor.md).
  nlohmann::json summary();

 private:
  void poll();
  void evaluatePending(double budget_s);
  void startReachableWhenSeeded();
  /// Opens run.mcap and starts the recorder (an error, not a failure, when the file cannot be made).
  void startRecording();
  void finishRecording();
  void collectReachable(double wait_s);
  void report(double now_s);
  /// Publishes the dashboard's state (and, every kOccupancyPeriodS or when `final`, its top-down view).
  void publishDashboard(double now_s, bool final = false);
  void writeOutputs();
  void runPlots();
  void takeScreenshot();
  LiveView liveView();
  std::map<int, RobotWire> wireByKind();
  nlohmann::json dashboardState(double now_s);
  nlohmann::json runSummary();
  std::uint64_t framesEvaluated() const { return backlog_ ? backlog_->evaluated() : 0; }
  std::uint64_t framesDropped() const { return (backlog_ ? backlog_->dropped() : 0) + bus_.framesDropped(); }
  std::size_t framesPending() const { return backlog_ ? backlog_->pending() : 0; }
  /// Every robot heard has sent its last report of the run (state finished).
  bool allRobotsFinished() const;

  MonitorConfig config_;
  std::string run_dir_;
  std::shared_ptr<spdlog::logger> log_;
  MonitorBus bus_;
  TrafficMeter meter_;
  WireMeter wire_;
  WireApportioner apportioner_;
  RobotTracker robots_;
  TeamMapView team_map_;
  TerminalView terminal_;
  DashboardServer dashboard_;
  LiveHistory history_;
  double start_s_ = 0.0;
  double sim_s_ = 0.0;
  std::uint32_t last_tick_ = 0;
  bool final_seen_ = false;
  bool wire_seen_ = false;
  std::string csv_;
  std::string wire_csv_;  ///< rows of wire.csv (only when statistics arrive)
  std::map<int, nlohmann::json> last_telemetry_;
  std::unique_ptr<EvaluationGrid> grid_;   ///< null when evaluation is off
  Eigen::AlignedBox3d bounds_W_;
  ExplorationMetrics metrics_;
  CoverageMetrics coverage_;                  ///< before backlog_, which counts into it
  scene::TriangleMesh mesh_W_;                ///< the world's mesh until the reachable volume's job takes it
  bool coverage_on_ = false;                  ///< evaluation and monitor.coverage.enabled
  Eigen::AlignedBox3d coverage_region_W_;     ///< the geofence, or the world's box without one
  std::map<int, Eigen::Vector3d> first_p_W_;  ///< each robot's true position in its first frame: the seeds
  std::unique_ptr<ReachableJob> reachable_job_;  ///< running, or done and not yet collected
  std::unique_ptr<FrameBacklog> backlog_;  ///< frames received, not yet evaluated (null when evaluation is off)
  std::ofstream mcap_file_;                 ///< run.mcap (open while recording)
  std::unique_ptr<RunRecorder> recorder_;  ///< null: no recording
  std::size_t components_overheard_ = 0;
  std::size_t ellipses_published_ = 0;
  static constexpr double kOccupancyPeriodS = 2.0;  ///< wall seconds between top-down views
  double occupancy_published_s_ = -1e9;
  double run_wall_s_ = 0.0;   ///< start to the end of listening (set when run() ends)
  double run_cpu_s_ = -1.0;   ///< the process's CPU seconds at that moment
};

/// This process's user + system CPU seconds so far (-1 if unknown).
double processCpuSeconds();

}  // namespace murmur::monitor
