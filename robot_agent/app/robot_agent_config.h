#pragma once

#include <array>
#include <string>
#include <utility>

#include "common/config/scenario_common.h"
#include "common/dds/dds_config.h"
#include "robot_agent/app/planning_node.h"
#include "robot_agent/fulldata/full_data_mapper.h"
#include "robot_agent/mapping/pipeline/frame_mapper.h"
#include "robot_agent/sharing/ingest_limiter.h"
#include "robot_agent/sharing/map_outbox.h"
#include "robot_agent/sharing/team_map_merger.h"
#include "robot_agent/sharing/team_sync.h"

namespace murmur::robot_agent {

/// The `robot` section: process-level behaviour of every robot.
struct RobotProcessConfig {
  double telemetry_period_s = 1.0;  ///< simulated seconds between Telemetry samples
  double hello_period_s = 0.5;      ///< wall seconds between hellos until world_sim lists the robot
  std::string state_dir;            ///< where the incarnation counter lives ("" = <run-dir>/state or ./murmur_state)
  double frame_wait_s = 5.0;        ///< wall seconds to wait for the depth frame of a camera tick
  double checkpoint_period_s = 5.0; ///< simulated seconds between store checkpoints (0 = only at exit)
  double drain_timeout_s = 5.0;     ///< after the final tick, wall seconds at most to deliver what waits
  bool digest_trace = false;        ///< append every change of the store digest to <state dir>/robot_K.digests.csv (measurements)

  template <class V>
  void visitFields(V& v) {
    v("telemetry_period_s", telemetry_period_s);
    v("hello_period_s", hello_period_s);
    v("state_dir", state_dir);
    v("frame_wait_s", frame_wait_s);
    v("checkpoint_period_s", checkpoint_period_s);
    v("drain_timeout_s", drain_timeout_s);
    v("digest_trace", digest_trace);
  }
  void validate(config::Issues& issues) const {
    issues.check(telemetry_period_s > 0.0, "telemetry_period_s", "must be > 0");
    issues.check(hello_period_s > 0.0, "hello_period_s", "must be > 0");
    issues.check(frame_wait_s > 0.0, "frame_wait_s", "must be > 0");
    issues.check(checkpoint_period_s >= 0.0, "checkpoint_period_s", "must be >= 0");
    issues.check(drain_timeout_s >= 0.0, "drain_timeout_s", "must be >= 0");
  }
};

/// Where a robot keeps its incarnation counter and checkpoint: `state_dir`, else
/// `<run-dir>/state`, else ./murmur_state.
inline std::string stateDirOf(const RobotProcessConfig& robot, const std::string& run_dir) {
  if (!robot.state_dir.empty()) return robot.state_dir;
  return run_dir.empty() ? "murmur_state" : run_dir + "/state";
}

/// The `network` section: how a robot shares its map with the team.
struct NetworkSection {
  bool share_map = true;                  ///< publish and merge map deltas
  sharing::TeamMapMerger::Config merge;   ///< validation bounds and held updates
  sharing::MapOutbox::Config outbox;      ///< coalescing and the link budget
  sharing::TeamSync::Config sync;         ///< catch-up of late and restarted teammates
  sharing::IngestLimiter::Config ingest;  ///< per-sender limits on received TEAM samples (flooding teammates)
  double ingest_log_period_s = 60.0;      ///< wall seconds between log lines about dropped TEAM samples

  template <class V>
  void visitFields(V& v) {
    v("share_map", share_map);
    v("merge", merge);
    v("outbox", outbox);
    v("sync", sync);
    v("ingest", ingest);
    v("ingest_log_period_s", ingest_log_period_s);
  }
  void validate(config::Issues& issues) const {
    issues.check(ingest_log_period_s > 0.0, "ingest_log_period_s", "must be > 0");
  }
};

/// The configurations of the paper's experiments (Sec. VI), each selected by one key.
enum class ExperimentConfig {
  kCustom,  ///< the scenario's own mapping and planning keys (GMM mapping)
  kE1,      ///< GMM mapping + view-library distance reward (the proposed system)
  kE2,      ///< full-data global occupancy grid (team's novel points) + view-library distance reward
  kE3,      ///< GMM mapping, no distance reward (alpha = 0)
  kE4,      ///< full-data global occupancy grid + frontier distance reward
};

/// YAML spellings of ExperimentConfig.
constexpr std::array<std::pair<ExperimentConfig, const char*>, 5> enumNames(ExperimentConfig) {
  return {{{ExperimentConfig::kCustom, "custom"},
           {ExperimentConfig::kE1, "E1"},
           {ExperimentConfig::kE2, "E2"},
           {ExperimentConfig::kE3, "E3"},
           {ExperimentConfig::kE4, "E4"}}};
}

/// The `experiment` section: which configuration the robot runs, and the full-data mapping
/// of E2/E4. E1-E4 override `planning.planner.distance_source` (and alpha for E3); every
/// other key is the scenario's, so the configurations differ in this one key.
struct ExperimentSection {
  ExperimentConfig config = ExperimentConfig::kCustom;
  fulldata::FullDataMapper::Config full_data;  ///< used by E2 and E4

  template <class V>
  void visitFields(V& v) {
    v("config", config);
    v("full_data", full_data);
  }
  void validate(config::Issues&) const {}
  /// True when the robot maps with the full-data global grid (E2, E4).
  bool fullData() const { return config == ExperimentConfig::kE2 || config == ExperimentConfig::kE4; }
};

/// The planning section an experiment configuration runs with.
inline PlanningSection planningFor(PlanningSection planning, ExperimentConfig config) {
  switch (config) {
    case ExperimentConfig::kCustom: break;
    case ExperimentConfig::kE1:
    case ExperimentConfig::kE2: planning.planner.distance_source = planning::DistanceSource::kViewLibrary; break;
    case ExperimentConfig::kE3:
      planning.planner.distance_source = planning::DistanceSource::kNone;
      planning.planner.problem.alpha = 0.0;
      break;
    case ExperimentConfig::kE4: planning.planner.distance_source = planning::DistanceSource::kFrontiers; break;
  }
  return planning;
}

/// The scenario sections robot_agent reads.
struct RobotAgentConfig {
  config::ScenarioCommon common;
  dds::DdsConfig dds;
  RobotProcessConfig robot;
  mapping::FrameMapper::Config mapping;
  PlanningSection planning;
  NetworkSection network;
  ExperimentSection experiment;

  template <class V>
  void visitFields(V& v) {
    common.visitFields(v);
    v("dds", dds);
    v("robot", robot);
    v("mapping", mapping);
    v("planning", planning);
    v("network", network);
    v("experiment", experiment);
  }
  void validate(config::Issues& issues) const { common.validate(issues); }
};

}  // namespace murmur::robot_agent
