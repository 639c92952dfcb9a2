#pragma once

#include <string>

#include "common/config/scenario_common.h"
#include "common/dds/dds_config.h"
#include "robot_agent/app/planning_node.h"
#include "robot_agent/mapping/pipeline/frame_mapper.h"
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

  template <class V>
  void visitFields(V& v) {
    v("telemetry_period_s", telemetry_period_s);
    v("hello_period_s", hello_period_s);
    v("state_dir", state_dir);
    v("frame_wait_s", frame_wait_s);
    v("checkpoint_period_s", checkpoint_period_s);
    v("drain_timeout_s", drain_timeout_s);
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

  template <class V>
  void visitFields(V& v) {
    v("share_map", share_map);
    v("merge", merge);
    v("outbox", outbox);
    v("sync", sync);
  }
  void validate(config::Issues&) const {}
};

/// The scenario sections robot_agent reads.
struct RobotAgentConfig {
  config::ScenarioCommon common;
  dds::DdsConfig dds;
  RobotProcessConfig robot;
  mapping::FrameMapper::Config mapping;
  PlanningSection planning;
  NetworkSection network;

  template <class V>
  void visitFields(V& v) {
    common.visitFields(v);
    v("dds", dds);
    v("robot", robot);
    v("mapping", mapping);
    v("planning", planning);
    v("network", network);
  }
  void validate(config::Issues& issues) const { common.validate(issues); }
};

}  // namespace murmur::robot_agent
