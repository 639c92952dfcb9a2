#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <spdlog/logger.h>

#include "robot_agent/app/ingest_log.h"
#include "robot_agent/app/map_backend.h"
#include "robot_agent/app/plan_report.h"
#include "robot_agent/app/planning_node.h"
#include "robot_agent/app/robot_agent_config.h"
#include "robot_agent/dds/robot_bus.h"

namespace murmur::robot_agent {

/// How a robot's run ended.
enum class AgentOutcome { kFinished, kInterrupted };

/// One robot's lockstep loop: joins the team clock, processes each tick (its depth frame into
/// the map backend and the planner, the team exchange, checkpoints, telemetry) and, after the
/// final tick, drains until the team agrees. What the map is (E1/E3's mixture or E2/E4's full
/// data) is the MapBackend's business.
class RobotAgentApp {
 public:
  /// `run_dir` receives map dumps and reports ("" = none).
  RobotAgentApp(RobotAgentConfig config, std::uint16_t robot, std::uint16_t incarnation, std::string run_dir,
                std::shared_ptr<spdlog::logger> log);

  /// Runs until the final tick or a stop request.
  AgentOutcome run();

 private:
  /// Processes one tick; false if its depth frame never arrived.
  bool processTick(const TickEvent& tick);
  void processFrame(const SensorFrame& frame);
  /// Views and the map backend's traffic, both ways.
  void exchange();
  void plan(std::uint32_t tick, double now_s);
  void publishTelemetry(const TickEvent& tick, msg::RobotState state);
  /// After the final tick: keeps exchanging until nothing waits and every teammate heard
  /// recently reports this robot's map digest, or the drain timeout.
  void drain(const TickEvent& last);
  /// Whether world_sim listing this robot at `tick` can mean this incarnation (not a dead predecessor).
  bool listingIsMine(std::uint32_t tick) const;
  /// Announces this robot to world_sim when a hello is due (or `now`).
  void helloIfDue(bool now = false);

  RobotAgentConfig config_;
  std::uint16_t robot_;
  std::uint16_t incarnation_;
  std::shared_ptr<spdlog::logger> log_;
  RobotBus bus_;
  std::unique_ptr<MapBackend> map_;
  PlanningNode planning_;
  PlanReport plan_report_;
  IngestLog ingest_log_;
  msg::RobotState state_ = msg::STATE_STARTING;
  double last_planning_ms_ = 0.0;
  std::uint32_t view_rejects_ = 0;
  std::uint32_t last_tick_ = 0;
  std::uint32_t first_tick_seen_ = 0;  ///< the first Clock tick received (0 = none yet)
  double last_hello_s_ = -1e9;
  double last_checkpoint_s_ = 0.0;
  double last_telemetry_s_ = -1e9;
  std::uint64_t ticks_processed_ = 0;
  std::uint64_t frames_ = 0;
  std::uint64_t frames_missing_ = 0;
  Eigen::Vector3d position_W_ = Eigen::Vector3d::Zero();
  double yaw_rad_ = 0.0;
};

}  // namespace murmur::robot_agent
