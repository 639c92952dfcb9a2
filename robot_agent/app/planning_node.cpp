#include "robot_agent/app/planning_node.h"

#include <algorithm>
#include <cmath>

#include "robot_agent/planning/trail_retreat.h"

namespace murmur::robot_agent {

namespace {
/// A plan whose start is this far from the true position is stale (the robot collided or
/// was moved): plan from rest at the true position instead.
constexpr double kStalePlanM = 0.05;
/// Poses along the flown plan checked against the library's views, this far apart in time.
constexpr double kVisitSampleS = 0.1;
}  // namespace

planning::PlanSupervisor::Config supervisorConfig(const PlanningSection& section) {
  planning::PlanSupervisor::Config c;
  c.give_up_after_s = section.give_up_after_s;
  c.stall_after_s = section.stall_after_s;
  c.stall_radius_m = section.stall_radius_m;
  c.stall_yaw_rad = section.stall_yaw_rad;
  c.brake_on_failure = section.confirm_with_own_evidence;
  return c;
}

PlanningNode::PlanningNode(const PlanningSection& config, const mapping::OccupancyGrid::Config& grid, std::uint16_t robot,
                           std::uint16_t incarnation, std::uint64_t seed)
    : config_(config),
      view_(config, grid),
      worker_(config, robot, incarnation),
      supervisor_(supervisorConfig(config)),
      contacts_(config.bumper),
      snapshot_(std::make_shared<const planning::GridSnapshot>()),
      seed_(seed) {}

bool PlanningNode::dueAt(double now_s) const {
  if (pending_) return now_s + 1e-9 >= pending_->start_s;
  return !plan_ || now_s + 1e-9 >= replan_at_s_ - config_.plan_ahead_s;
}

void PlanningNode::mergeViews(const planning::ViewLibraryDelta& delta) {
  worker_.mergeViews(delta);  // held while the worker owns the library
  if (!pending_) views_ = worker_.library().size();
}

std::optional<motion::FlatState> PlanningNode::onPlan(double now_s) const {
  if (!plan_ || stopped_) return std::nullopt;
  std::optional<motion::FlatState> s = plan_->evaluate(now_s);
  if (!s || (s->position_m - position_W_).norm() >= kStalePlanM) return std::nullopt;
  return s;
}

motion::FlatState PlanningNode::startState(const Eigen::Vector3d& position_W, double yaw_rad, double now_s) const {
  if (std::optional<motion::FlatState> s = onPlan(now_s)) {
    s->position_m = position_W;  // the true position; velocity and acceleration from the plan
    return *s;
  }
  motion::FlatState rest;
  rest.position_m = position_W;
  rest.yaw_rad = yaw_rad;
  return rest;
}

void PlanningNode::prepareSnapshot(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& position_W, double yaw_rad) {
  if (view_.follow(position_W)) worker_.addOwnPlace(position_W);
  snapshot_.reset();  // no search holds it now: the view refills the same buffer
  std::shared_ptr<planning::GridSnapshot> snapshot = view_.prepare(grid, contacts_, worker_.information());
  if (config_.settle_unresolved) {
    scratch_cells_.clear();
    worker_.uncertainCells(*snapshot, {position_W, yaw_rad}, scratch_cells_);
    view_.settle(*snapshot, scratch_cells_);
  }
  snapshot_ = std::move(snapshot);
}

planning::ViewLibraryDelta PlanningNode::consumeVisitedViews(const Eigen::Vector3d& position_W, double yaw_rad,
                                                             double now_s) {
  std::vector<planning::ViewPose> flown{{position_W, yaw_rad}};
  if (plan_)
    for (double t = std::max(visits_checked_s_, plan_->startTime()); t < now_s; t += kVisitSampleS)
      if (const std::optional<motion::FlatState> s = plan_->evaluate(t)) flown.push_back({s->position_m, s->yaw_rad});
  visits_checked_s_ = now_s;
  const auto stamp_ns = static_cast<std::uint64_t>(std::llround(std::max(now_s, 0.0) * 1e9));
  return worker_.library().consumeVisited(flown, stamp_ns);
}

ReplanOutcome PlanningNode::replan(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& position_W, double yaw_rad,
                                   double now_s, std::vector<Eigen::Vector3d> outside_frontiers_W) {
  position_W_ = position_W;
  yaw_rad_ = yaw_rad;
  // Short of its own plan: something stopped the body (docs/planning.md, "Bumper").
  stopped_ = plan_ && contacts_.observe(*plan_, position_W, now_s);
  if (stopped_ && config_.give_up_after_hits > 0 && contacts_.hitsAt(position_W) >= config_.give_up_after_hits)
    pinned_W_ = position_W;
  if (pinned_W_ && (*pinned_W_ - position_W).norm() > config_.bumper.stale_m) pinned_W_.reset();  // moved (e.g. put back)
  supervisor_.watch(position_W, yaw_rad, now_s);
  planning::ViewLibraryDelta carried;  // a vetoed search's library changes
  bool vetoed = false;
  if (pending_) {
    Searched searched = worker_.take();
    const Pending pending = *pending_;
    pending_.reset();
    planning::PlanResult& result = searched.result;
    // The search started from where the plan would be now; if the robot is elsewhere (it
    // collided), that plan is stale: plan again from the true state.
    const bool on_track =
        !stopped_ && (result.states.empty() || (result.states.front().position_m - position_W).norm() < kStalePlanM);
    if (!on_track) {
      // Stale (the robot collided): publish the library's changes, plan from rest next tick.
      plan_.reset();
      views_ = worker_.library().size();
      return ReplanOutcome{result.status, std::nullopt, std::move(result.view_delta), 0.0, 0.0, 0.0, {}, result.iterations};
    }
    if (worker_.stillConfirmed(result, now_s)) return finish(std::move(searched), pending.start_s, pending.leave);
    // What the camera saw during the search vetoes the first action: search again now, from
    // here, on the evidence as it is (the library's changes so far go out with that search's).
    vetoed = true;
    carried = std::move(result.view_delta);
  }
  if (pinned_W_) {  // stopped here again and again: nothing to search for, command nothing more
    Searched none;
    none.result.status = planning::PlannerStatus::kNoSafePlan;
    none.result.view_delta = std::move(carried);
    return finish(std::move(none), now_s, std::nullopt);
  }
  prepareSnapshot(grid, position_W, yaw_rad);
  planning::ViewLibraryDelta taken = consumeVisitedViews(position_W, yaw_rad, now_s);
  views_ = worker_.library().size();  // before a search starts: from then on the worker owns the library
  const std::optional<planning::LeaveRegion> leave = supervisor_.leave();
  taken.prepend(carried);  // a vetoed search's changes go out with this instant's
  // Stopped short of its plan, even close by: the plan no longer says where the body will be.
  if (config_.plan_ahead_s > 0.0 && plan_ && !stopped_ && replan_at_s_ > now_s + 1e-9) {
    if (const std::optional<motion::FlatState> start = plan_->evaluate(replan_at_s_)) {
      // Search on the worker from the state the current plan reaches at its action's end; its
      // plan takes over exactly then.
      worker_.start(snapshot_, SearchRequest{*start, replan_at_s_, seed_ + replans_++, leave, std::move(outside_frontiers_W)});
      pending_ = Pending{replan_at_s_, leave};
      ReplanOutcome out{planning::PlannerStatus::kPlanned, std::nullopt, std::move(taken), 0.0, 0.0, 0.0, {}, 0};
      out.pending = true;
      return out;
    }
  }
  const SearchRequest request{startState(position_W, yaw_rad, now_s), now_s, seed_ + replans_++, leave,
                              std::move(outside_frontiers_W)};
  Searched searched = worker_.run(*snapshot_, request);
  // One delta for this instant: the views taken and Algorithm 1's changes (same stamp).
  searched.result.view_delta.prepend(taken);
  ReplanOutcome out = finish(std::move(searched), now_s, leave);
  out.vetoed = vetoed;
  return out;
}

bool PlanningNode::planLeadsCloser(const planning::SafeSet& safe, double now_s) const {
  const double radius_m = safe.config().collision_radius_m;
  // Clearances are between cell centres: passing beside something changes them by up to a
  // cell without coming any closer, so only a cell's worth less counts as closer.
  const double closer_m = safe.clearance_m(position_W_).value_or(0.0) - snapshot_->resolution_m;
  for (double t = now_s; t <= plan_->endTime() + 1e-9; t += safe.config().sample_interval_s) {
    const std::optional<double> c = safe.clearance_m(plan_->evaluate(t)->position_m);
    if (!c || (*c < radius_m && *c < closer_m)) return true;
  }
  return false;
}

std::optional<Eigen::Vector3d> PlanningNode::retreatTarget(double now_s) const {
  const auto free_max = static_cast<float>(config_.planner.safe_set.free_max_probability);
  // A chord that retraces the trail flies through the volume the body itself swept; any other
  // must keep what the robot saw (the very flight a retreat commands: finish(), kRetreat).
  const planning::ChordConfirmed confirmed = [&](const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) {
    if (planning::chordFollowsTrail(view_.trail(), from_W, to_W, kRetraceToleranceM)) return true;
    const motion::PolyTrajectory flight = planning::restToRest(from_W, to_W, yaw_rad_, 0.0, config_.retreat_duration_s);
    return worker_.confirmsWayBack(flight.segments().front(), now_s);
  };
  // Still where something stopped it: straight back, away from all that could have done so,
  // the way its body just came (its own evidence holds the contact's surface within the body).
  if (const std::optional<planning::ContactMap::Contact> contact = contacts_.at(position_W_))
    if (std::optional<Eigen::Vector3d> back = planning::contactBackOffTarget(
            contact->stop_W, contact->direction_W, *snapshot_, config_.bumper.back_off_m, free_max))
      return back;
  if (config_.retreat_m <= 0.0) return std::nullopt;
  return planning::trailRetreatTarget(view_.trail(), position_W_, *snapshot_, config_.retreat_m, free_max,
                                      retreat_starts_W_, confirmed);
}

std::optional<PlanningNode::RetreatFlight> PlanningNode::retreatFlight(double now_s) const {
  if (const std::optional<Eigen::Vector3d> target = retreatTarget(now_s))
    return RetreatFlight{planning::restToRest(position_W_, *target, yaw_rad_, now_s, config_.retreat_duration_s), 0.0};
  if (config_.retrace_m <= 0.0 || config_.retreat_m <= 0.0) return std::nullopt;
  // Farther back for every retrace that already started here: the robot came back to where
  // it was stuck, so the way out lies deeper in its own past.
  const auto again = std::count_if(retrace_starts_W_.begin(), retrace_starts_W_.end(), [&](const Eigen::Vector3d& p) {
    return (p - position_W_).norm() <= config_.stall_radius_m;
  });
  const double length_m = config_.retrace_m * static_cast<double>(1 << std::min<long>(again, 3));
  std::vector<Eigen::Vector3d> path =
      planning::trailRetracePath(view_.trail(), length_m, 2.0 * kRetraceToleranceM, kRetraceToleranceM);
  if (path.size() < 2 || (path.back() - position_W_).norm() < config_.retreat_m) return std::nullopt;
  path.front() = position_W_;  // from where the body is (the newest trail point, within 5 cm)
  double flown_m = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) flown_m += (path[i] - path[i - 1]).norm();
  // The straight retreat's peak speed: 1.875 retreat_m / retreat_duration_s.
  const double peak_speed_mps = 1.875 * config_.retreat_m / config_.retreat_duration_s;
  return RetreatFlight{planning::restToRestPath(path, yaw_rad_, now_s, peak_speed_mps, kMinRetraceSegmentS), flown_m};
}

ReplanOutcome PlanningNode::finish(Searched searched, double now_s, const std::optional<planning::LeaveRegion>& left) {
  planning::PlanResult& result = searched.result;
  views_ = worker_.library().size();
  ReplanOutcome out{result.status,         std::nullopt,           std::move(result.view_delta), result.reward,
                    result.information_nats, result.distance_gain_m, result.actions,                result.iterations};
  out.left = left;
  const std::optional<motion::FlatState> on_plan = onPlan(now_s);
  planning::ReplanInput in;
  in.now_s = now_s;
  in.status = result.status;
  in.has_plan = !result.trajectory.empty();
  in.escape = searched.escape;
  in.flying = on_plan && now_s < plan_->endTime();
  in.pinned = pinned_W_.has_value();
  const std::optional<RetreatFlight> retreat =
      result.status == planning::PlannerStatus::kNoSafePlan && !in.flying && !in.pinned ? retreatFlight(now_s) : std::nullopt;
  in.retreat_available = retreat.has_value();
  in.plan_leads_closer = in.flying && searched.safe && planLeadsCloser(*searched.safe, now_s);
  const planning::ReplanDecision d = supervisor_.decide(in);
  out.state = d.state;
  out.stuck = d.stuck;
  out.pinned = d.pinned;
  switch (d.action) {
    case planning::ReplanAction::kAdopt:
      plan_ = result.trajectory;
      replan_at_s_ = result.execute_until_s;
      retreat_starts_W_.clear();
      out.command = plan_;
      out.escape = searched.escape;
      break;
    case planning::ReplanAction::kRetreat:
      retreat_starts_W_.push_back(position_W_);
      if (retreat->retrace_m > 0.0) {
        retrace_starts_W_.push_back(position_W_);
        if (retrace_starts_W_.size() > kMaxRetraceStarts) retrace_starts_W_.pop_front();
      }
      plan_ = retreat->trajectory;
      out.retrace_m = retreat->retrace_m;
      replan_at_s_ = plan_->endTime();
      out.command = plan_;
      out.retreat = true;
      break;
    case planning::ReplanAction::kBrake:
      plan_ = planning::brakeToRest(*on_plan, now_s, config_.planner.primitives.max_acceleration_mps2);
      replan_at_s_ = now_s + d.retry_s;
      out.command = plan_;
      out.brake = true;
      break;
    case planning::ReplanAction::kKeep:
    case planning::ReplanAction::kHold:
      replan_at_s_ = now_s + d.retry_s;  // keep flying the last safe plan (it ends at rest), try again
      break;
  }
  return out;
}

}  // namespace murmur::robot_agent
