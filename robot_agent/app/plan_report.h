#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>
#include <spdlog/logger.h>

#include "idl/telemetry.h"
#include "robot_agent/app/planning_node.h"

namespace murmur::robot_agent {

/// Turns each replan's outcome into the robot's reported state and its log lines: the stall
/// warning (once per stall ball), braking, giving up, nothing left to explore.
class PlanReport {
 public:
  /// `stall_after_s`, `give_up_after_s`: the planning section's rules, quoted in the log.
  PlanReport(double stall_after_s, double give_up_after_s, std::shared_ptr<spdlog::logger> log)
      : stall_after_s_(stall_after_s), give_up_after_s_(give_up_after_s), log_(std::move(log)) {}

  /// The state after `outcome` at simulated now_s, from `state`, with the body at position_W;
  /// `contacts` is what the bumper holds (quoted when the robot is pinned).
  msg::RobotState onOutcome(const ReplanOutcome& outcome, msg::RobotState state, const Eigen::Vector3d& position_W,
                            double now_s, const planning::ContactMap& contacts);

 private:
  double stall_after_s_;
  double give_up_after_s_;
  std::shared_ptr<spdlog::logger> log_;
  std::string last_command_;     ///< what the last commanded plan promised (for the stall warning)
  bool stall_reported_ = false;  ///< the stall watchdog's current ball has been logged
};

}  // namespace murmur::robot_agent
