#pragma once

#include <cstddef>
#include <string>

#include "common/config/scenario_common.h"
#include "common/dds/dds_config.h"
#include <Eigen/Core>

#include "monitor/dashboard/dashboard_server.h"
#include "monitor/evaluation/coverage_metrics.h"
#include "monitor/evaluation/evaluation_grid.h"
#include "monitor/evaluation/exploration_metrics.h"
#include "monitor/recording/run_recorder.h"
#include "monitor/terminal/terminal_view.h"
#include "monitor/traffic/wire_apportion.h"
#include "world_sim/motion/collision_checker.h"
#include "world_sim/scene/world_config.h"

namespace murmur::monitor {

/// The `monitor` section.
struct MonitorSection {
  double print_period_s = 1.0;   ///< wall seconds between live-view redraws and CSV rows
  double window_s = 5.0;         ///< sliding window of the rates, simulated seconds
  double drain_after_final_s = 1.5;  ///< keep listening this long after the final tick (and the frame backlog)
  bool evaluate = true;              ///< build the independent evaluation grid from every depth frame
  int frame_queue_depth = 256;       ///< depth frames held per robot while the evaluation catches up
  double evaluation_budget_s = 0.25; ///< wall seconds of evaluation per loop turn, so the views stay live
  int evaluation_frame_stride = 1;   ///< evaluate every n-th depth frame of each robot (reduced rate for large teams)
  double max_backlog_drain_s = 5.0;  ///< after the final tick, evaluate the backlog at most this long (the launcher's grace_s bounds it too)
  bool wire_statistics = true;       ///< read Fast DDS RTPS_SENT statistics (on-the-wire bytes)
  bool plots = true;                 ///< write traffic.png / entropy.png at the end (python3 + matplotlib)
  std::string config_name;           ///< the run's configuration label in the summary (e.g. "E1"); "" = the scenario's name
  WireApportioner::Config wire_apportion;  ///< how measured wire bytes are split by kind
  TerminalView::Config terminal;      ///< the live table in the terminal
  DashboardServer::Config dashboard;  ///< the live web dashboard
  EvaluationGrid::Config evaluation;  ///< the ground-truth grid that every robot's frames fill (docs/evaluation.md)
  ExplorationMetrics::Config metrics;  ///< entropy, explored time and the paper's figures
  CoverageMetrics::Config coverage;  ///< coverage of the reachable volume (docs/evaluation.md)
  RunRecorder::Config recording;     ///< run.mcap: what the monitor overheard (docs/monitor.md)

  template <class V>
  void visitFields(V& v) {
    v("print_period_s", print_period_s);
    v("window_s", window_s);
    v("drain_after_final_s", drain_after_final_s);
    v("evaluate", evaluate);
    v("frame_queue_depth", frame_queue_depth);
    v("evaluation_budget_s", evaluation_budget_s);
    v("evaluation_frame_stride", evaluation_frame_stride);
    v("max_backlog_drain_s", max_backlog_drain_s);
    v("wire_statistics", wire_statistics);
    v("plots", plots);
    v("config_name", config_name);
    v("wire_apportion", wire_apportion);
    v("terminal", terminal);
    v("dashboard", dashboard);
    v("evaluation", evaluation);
    v("metrics", metrics);
    v("coverage", coverage);
    v("recording", recording);
  }
  void validate(config::Issues& issues) const {
    issues.check(print_period_s > 0.0, "print_period_s", "must be > 0");
    issues.check(window_s > 0.0, "window_s", "must be > 0");
    issues.check(drain_after_final_s >= 0.0, "drain_after_final_s", "must be >= 0");
    issues.check(frame_queue_depth >= 1 && frame_queue_depth <= 4096, "frame_queue_depth", "must be in 1..4096");
    issues.check(evaluation_budget_s > 0.0, "evaluation_budget_s", "must be > 0");
    issues.check(evaluation_frame_stride >= 1 && evaluation_frame_stride <= 100, "evaluation_frame_stride", "must be in 1..100");
    issues.check(max_backlog_drain_s >= 0.0, "max_backlog_drain_s", "must be >= 0");
  }
};

/// The key of world_sim's `sim` section the monitor reads (world_sim checks the rest): the robot
/// body whose centre the reachable volume holds.
struct SimBodyKeys {
  static constexpr bool kPartOfSection = true;
  motion::CollisionChecker::Config collision;  ///< radius_m: the body radius world_sim collides with

  template <class V>
  void visitFields(V& v) {
    v("collision", collision);
  }
};

/// The keys of the robots' `planning` section the monitor reads (the robots check the rest): the
/// geofence that bounds the reachable volume.
struct PlanningFenceKeys {
  static constexpr bool kPartOfSection = true;
  Eigen::Vector3d geofence_min_m{1.0, 1.0, 1.0};  ///< min > max on every axis (the default): no fence
  Eigen::Vector3d geofence_max_m{-1.0, -1.0, -1.0};

  template <class V>
  void visitFields(V& v) {
    v("geofence_min_m", geofence_min_m);
    v("geofence_max_m", geofence_max_m);
  }
  /// True when a fence is set (the robots' rule: min <= max on every axis).
  bool hasGeofence() const { return (geofence_min_m.array() <= geofence_max_m.array()).all(); }
};

/// The key of the robots' `robot` section the monitor reads (the robots check the rest): how long
/// a robot may drain after the final tick, which bounds the monitor's wait for its last report.
struct RobotDrainKeys {
  static constexpr bool kPartOfSection = true;
  double drain_timeout_s = 5.0;  ///< after the final tick, wall seconds at most to deliver what waits

  template <class V>
  void visitFields(V& v) {
    v("drain_timeout_s", drain_timeout_s);
  }
};

/// The scenario sections the monitor reads.
struct MonitorConfig {
  config::ScenarioCommon common;
  dds::DdsConfig dds;
  MonitorSection monitor;
  scene::WorldConfig world;  ///< the same world as world_sim's: the evaluation grid covers its bounding box
  SimBodyKeys sim;
  PlanningFenceKeys planning;
  RobotDrainKeys robot;

  template <class V>
  void visitFields(V& v) {
    common.visitFields(v);
    v("dds", dds);
    v("monitor", monitor);
    v("world", world);
    v("sim", sim);
    v("planning", planning);
    v("robot", robot);
  }
  void validate(config::Issues& issues) const { common.validate(issues); }
};

}  // namespace murmur::monitor
