#include "robot_agent/app/plan_report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace murmur::robot_agent {

msg::RobotState PlanReport::onOutcome(const ReplanOutcome& outcome, msg::RobotState state, const Eigen::Vector3d& p_W,
                                      double now_s, const planning::ContactMap& contacts) {
  if (outcome.left && !stall_reported_) {
    log_->warn("its plans kept it within {:.2f} m of ({:.2f}, {:.2f}, {:.2f}) for {:.0f} s while exploring (last plan: {}); "
               "its plans must leave there now: {}",
               outcome.left->radius_m, outcome.left->centre_W.x(), outcome.left->centre_W.y(), outcome.left->centre_W.z(),
               stall_after_s_, last_command_.empty() ? "none" : last_command_, planning::toString(outcome.status));
    stall_reported_ = true;
  } else if (!outcome.left && !outcome.pending) {
    stall_reported_ = false;
  }
  if (outcome.vetoed)
    log_->info("its own camera vetoed the plan searched ahead at t = {:.1f} s at ({:.2f}, {:.2f}, {:.2f}); searched "
               "again from there",
               now_s, p_W.x(), p_W.y(), p_W.z());
  if (outcome.command) {
    last_command_ = fmt::format("reward {:.3f} (information {:.3f} nats, distance gain {:.3f} m), actions {}",
                                outcome.reward, outcome.information_nats, outcome.distance_gain_m,
                                fmt::join(outcome.actions, " "));
    if (outcome.retrace_m > 0.0) {
      const Eigen::Vector3d to_W = outcome.command->evaluate(outcome.command->endTime())->position_m;
      log_->info("retracing {:.1f} m of its own trail at t = {:.1f} s from ({:.2f}, {:.2f}, {:.2f}) to ({:.2f}, {:.2f}, "
                 "{:.2f}): nothing ahead is safe and no straight way back is",
                 outcome.retrace_m, now_s, p_W.x(), p_W.y(), p_W.z(), to_W.x(), to_W.y(), to_W.z());
    }
    if (outcome.brake)
      log_->info("braking at t = {:.1f} s at ({:.2f}, {:.2f}, {:.2f}): no new plan ({}), so it stops where its own "
                 "camera confirmed the way",
                 now_s, p_W.x(), p_W.y(), p_W.z(), planning::toString(outcome.status));
    log_->debug("{} at t = {:.1f} s from ({:.2f}, {:.2f}, {:.2f}): {}, {} iterations",
                outcome.retreat ? "retreat" : (outcome.brake ? "brake" : (outcome.escape ? "escape plan" : "plan")),
                now_s, p_W.x(), p_W.y(), p_W.z(), last_command_, outcome.iterations);
    return msg::STATE_EXPLORING;
  }
  if (outcome.status == planning::PlannerStatus::kNothingToGain) {
    if (state != msg::STATE_DONE) log_->info("nothing left worth exploring within reach at t = {:.1f} s", now_s);
    return msg::STATE_DONE;
  }
  if (outcome.pinned) {
    if (state != msg::STATE_DONE)
      log_->warn("stopped {} times at ({:.2f}, {:.2f}, {:.2f}) by something its map does not hold; cannot get free: "
                 "reporting done",
                 contacts.hitsAt(p_W), p_W.x(), p_W.y(), p_W.z());
    return msg::STATE_DONE;
  }
  if (outcome.stuck) {
    if (state != msg::STATE_DONE)
      log_->warn("no safe plan for {:.0f} s at ({:.2f}, {:.2f}, {:.2f}), last: {}; cannot move on: reporting done",
                 give_up_after_s_, p_W.x(), p_W.y(), p_W.z(), planning::toString(outcome.status));
    return msg::STATE_DONE;
  }
  if (!outcome.pending)  // pending: the search started ahead runs on the worker
    log_->debug("replan at t = {:.1f} s: {}; keeping the last safe plan", now_s, planning::toString(outcome.status));
  return state;
}

}  // namespace murmur::robot_agent
