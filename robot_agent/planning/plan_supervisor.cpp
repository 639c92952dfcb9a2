#include "robot_agent/planning/plan_supervisor.h"

#include <algorithm>
#include <cmath>

namespace murmur::planning {

const char* toString(SupervisorState state) {
  for (const auto& [value, name] : enumNames(SupervisorState{}))
    if (value == state) return name;
  return "unknown";
}

std::optional<LeaveRegion> PlanSupervisor::watch(const Eigen::Vector3d& position_W, double yaw_rad, double now_s) {
  if (config_.stall_after_s <= 0.0) return std::nullopt;
  const bool moved = (position_W - still_W_).norm() > config_.stall_radius_m;
  if (still_since_s_ < 0.0 || moved) {  // moved, or starts watching: a new ball, one way faced
    still_W_ = position_W;
    faced_yaws_rad_.assign(1, yaw_rad);
    still_since_s_ = now_s;
    leave_.reset();
    return std::nullopt;
  }
  const bool new_way = std::all_of(faced_yaws_rad_.begin(), faced_yaws_rad_.end(), [&](double faced) {
    return std::abs(std::remainder(yaw_rad - faced, 2.0 * M_PI)) > config_.stall_yaw_rad;
  });
  if (new_way) {  // turning to look somewhere it has not looked from here is exploring
    faced_yaws_rad_.push_back(yaw_rad);
    still_since_s_ = now_s;
    leave_.reset();
    return std::nullopt;
  }
  if (!leave_ && now_s - still_since_s_ >= config_.stall_after_s) leave_ = LeaveRegion{still_W_, config_.stall_radius_m};
  return leave_;
}

ReplanDecision PlanSupervisor::decide(const ReplanInput& in) {
  if (last_plan_s_ < 0.0) last_plan_s_ = in.now_s;
  ReplanDecision d;
  const bool nothing_to_gain = in.status == PlannerStatus::kNothingToGain;
  if (nothing_to_gain) {  // done: standing still is right, not a stall
    still_since_s_ = -1.0;
    leave_.reset();
  }
  if (in.pinned) {  // every way it tried from here was blocked: command nothing more
    d = {ReplanAction::kHold, SupervisorState::kGivingUp, config_.done_recheck_s, true, true};
  } else if (in.status == PlannerStatus::kPlanned && in.has_plan) {
    last_plan_s_ = in.now_s;
    d.action = ReplanAction::kAdopt;
    d.state = in.escape ? SupervisorState::kEscaping : (leave_ ? SupervisorState::kStalled : SupervisorState::kExploring);
  } else {
    d.stuck = !nothing_to_gain && config_.give_up_after_s > 0.0 && in.now_s - last_plan_s_ >= config_.give_up_after_s;
    if (in.status == PlannerStatus::kNoSafePlan && !in.flying && !d.stuck && in.retreat_available) {
      // Nothing safe ahead and not flying a plan: back off along the trail.
      d.action = ReplanAction::kRetreat;
      d.state = SupervisorState::kRetreating;
    } else if (in.flying && !d.stuck &&
               (config_.brake_on_failure || (in.status == PlannerStatus::kNoSafePlan && in.plan_leads_closer))) {
      // Flying without a new plan: stop along the way the first action was confirmed with
      // (or, unconfirmed, when the plan leads closer to what the map holds).
      d = {ReplanAction::kBrake, SupervisorState::kBraking, config_.retry_s, false, false};
    } else {
      // Go on with the last safe plan (it ends at rest) and try again soon.
      d.action = ReplanAction::kKeep;
      d.retry_s = nothing_to_gain ? config_.done_recheck_s : config_.retry_s;
      d.state = nothing_to_gain ? SupervisorState::kDone : (d.stuck ? SupervisorState::kGivingUp : state_);
    }
  }
  state_ = d.state;
  return d;
}

}  // namespace murmur::planning
