#include "robot_agent/app/planning_node.h"

#include "robot_agent/planning/geofence.h"
#include "robot_agent/planning/trail_retreat.h"

#include <algorithm>
#include <cmath>

namespace murmur::robot_agent {

namespace {
/// A plan whose start is this far from the true position is stale (the robot collided or
/// was moved): plan from rest at the true position instead.
constexpr double kStalePlanM = 0.05;
constexpr float kKnownFreeProbability = 0.12F;  // the mapping grid's free clamp
/// Poses along the flown plan checked against the library's views, this far apart in time.
constexpr double kVisitSampleS = 0.1;
/// After a replan without a new plan, try again this much later; once done, less often.
constexpr double kRetryS = 0.5;
constexpr double kDoneRecheckS = 2.0;
/// World cell (i, j, k) of a snapshot cell, packed 21 bits per axis (+-1e6 cells).
std::int64_t packCell(const Eigen::Vector3i& w) {
  constexpr std::int64_t kBias = 1 << 20;
  return ((w.x() + kBias) << 42) | ((w.y() + kBias) << 21) | (w.z() + kBias);
}
std::int64_t packWorldCell(const planning::GridSnapshot& g, const Eigen::Vector3i& ijk) {
  return packCell(ijk + (g.origin_W / g.resolution_m).array().round().cast<int>().matrix());
}
Eigen::Vector3i unpackWorldCell(std::int64_t key) {
  constexpr std::int64_t kBias = 1 << 20, kMask = (1 << 21) - 1;
  return {static_cast<int>(((key >> 42) & kMask) - kBias), static_cast<int>(((key >> 21) & kMask) - kBias),
          static_cast<int>((key & kMask) - kBias)};
}
planning::ExplorationPlanner::Config escapeConfig(const PlanningSection& section) {
  planning::ExplorationPlanner::Config c = section.planner;
  if (section.escape_collision_radius_m > 0.0) c.safe_set.collision_radius_m = section.escape_collision_radius_m;
  if (section.escape_never_closer) c.never_closer_up_to_m = section.planner.safe_set.collision_radius_m;
  return c;
}
}  // namespace

PlanningNode::PlanningNode(const PlanningSection& config, const mapping::OccupancyGrid::Config& grid, std::uint16_t robot,
                           std::uint16_t incarnation, std::uint64_t seed)
    : config_(config),
      builder_(grid),
      planner_(config.planner),
      escape_planner_(escapeConfig(config)),
      library_(config.planner.view_library, robot, incarnation),
      seed_(seed),
      graph_(config.roadmap),
      evidence_(config.own_evidence),
      contacts_(config.bumper) {}

PlanningNode::~PlanningNode() {
  if (pending_ && pending_->result.valid()) pending_->result.wait();
}

bool PlanningNode::dueAt(double now_s) const {
  if (pending_) return now_s + 1e-9 >= pending_->start_s;
  return !plan_ || now_s + 1e-9 >= replan_at_s_ - config_.plan_ahead_s;
}

void PlanningNode::mergeViews(const planning::ViewLibraryDelta& delta) {
  if (pending_) {
    held_views_.push_back(delta);  // the worker owns the library until its search ends
    return;
  }
  library_.merge(delta);
  views_ = library_.size();
}

void PlanningNode::addTeamPlaces(std::span<const TeamPlace> places) {
  if (pending_) {
    held_places_.insert(held_places_.end(), places.begin(), places.end());
    return;
  }
  for (const TeamPlace& p : places) graph_.addPlace(p.trail, p.order, p.position_W);
}

void PlanningNode::observe(const sensor::DepthImage& frame, const Eigen::Vector3d& body_W, double now_s) {
  if (!config_.confirm_with_own_evidence) return;
  if (pending_) {
    HeldFrame held{{frame.depth_mm.begin(), frame.depth_mm.end()}, frame, body_W, now_s};
    held.image.depth_mm = held.depth_mm;
    held_frames_.push_back(std::move(held));
    return;
  }
  // The launch site and the body's own volume are free without having been seen (as in the
  // planner's snapshot, carveKnownFree).
  if (!start_W_) evidence_.markFree(body_W, config_.start_free_radius_m, now_s);
  evidence_.markFree(body_W, config_.trail_free_radius_m, now_s);
  evidence_.integrate(frame, now_s);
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

void PlanningNode::carveSphere(planning::GridSnapshot& snapshot, const Eigen::Vector3d& center_W, double radius_m) {
  snapshot.forEachCellInBall(center_W, radius_m, [](float& p) { p = std::min(p, kKnownFreeProbability); });
}

void PlanningNode::carveKnownFree(planning::GridSnapshot& snapshot) const {
  // What is free without having been seen: the launch site (robots are put down in a clear
  // spot) and the volume the body swept. The forward camera never sees right around the
  // robot, so without this the start is "unknown" and no plan is ever safe. Only true free
  // space may be carved: carving more lets the planner fly into what it never saw.
  if (start_W_) carveSphere(snapshot, *start_W_, config_.start_free_radius_m);
  for (const Eigen::Vector3d& p : trail_W_) carveSphere(snapshot, p, config_.trail_free_radius_m);
}

void PlanningNode::fenceOutside(planning::GridSnapshot& snapshot) const {
  planning::fenceOutside(snapshot, config_.geofence_min_m, config_.geofence_max_m);
}

void PlanningNode::prepareSnapshot(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& position_W) {
  if (!start_W_) start_W_ = position_W;
  if (trail_W_.empty() || (trail_W_.back() - position_W).norm() > 0.05) {
    trail_W_.push_back(position_W);
    graph_.addPlace(planning::TravelGraph::kOwnTrail, trail_places_++, position_W);
  }
  while (static_cast<int>(trail_W_.size()) > std::max(1, config_.trail_length)) trail_W_.pop_front();
  builder_.fill(grid, snapshot_);
  carveKnownFree(snapshot_);
  fenceOutside(snapshot_);
  contacts_.apply(snapshot_);
  const Eigen::Vector3i origin = (snapshot_.origin_W / snapshot_.resolution_m).array().round().cast<int>();
  // Only while still uncertain: a settled cell seen free since is free (and only uncertain
  // cells are settled, which the safe set avoids anyway, so safety never changes).
  const planning::InformationReward& information = planner_.information();
  for (const std::int64_t key : unresolved_)
    if (const Eigen::Vector3i ijk = unpackWorldCell(key) - origin; snapshot_.contains(ijk)) {
      float& p = snapshot_.occupancy[static_cast<std::size_t>(snapshot_.linear(ijk))];
      if (const double o = information.rewardOccupancy(p); o > 0.0 && o < 1.0) p = 1.0F;
    }
}

void PlanningNode::settleUnresolved(const planning::ViewPose& pose) {
  if (!config_.settle_unresolved) return;
  scratch_cells_.clear();
  planner_.information().uncertainCells(snapshot_, pose, scratch_cells_);
  for (const std::int64_t index : scratch_cells_) {
    snapshot_.occupancy[static_cast<std::size_t>(index)] = 1.0F;
    unresolved_.insert(packWorldCell(snapshot_, snapshot_.unlinear(index)));
  }
}

planning::ViewLibraryDelta PlanningNode::consumeVisitedViews(const Eigen::Vector3d& position_W, double yaw_rad,
                                                             double now_s) {
  std::vector<planning::ViewPose> flown{{position_W, yaw_rad}};
  if (plan_)
    for (double t = std::max(visits_checked_s_, plan_->startTime()); t < now_s; t += kVisitSampleS)
      if (const std::optional<motion::FlatState> s = plan_->evaluate(t)) flown.push_back({s->position_m, s->yaw_rad});
  visits_checked_s_ = now_s;
  const auto stamp_ns = static_cast<std::uint64_t>(std::llround(std::max(now_s, 0.0) * 1e9));
  return library_.consumeVisited(flown, stamp_ns);
}

PlanningNode::Searched PlanningNode::search(const motion::FlatState& start, double t_s, std::uint64_t seed,
                                            const std::optional<planning::LeaveRegion>& leave) {
  const bool roadmap = config_.roadmap_distance && config_.planner.distance_source == planning::DistanceSource::kViewLibrary;
  const planning::PlanRequest request{.start = start,
                                      .now_s = t_s,
                                      .seed = seed,
                                      .outside_frontiers_W = outside_frontiers_W_,
                                      .must_leave = leave,
                                      .evidence = config_.confirm_with_own_evidence ? &evidence_ : nullptr,
                                      .graph = roadmap ? &graph_ : nullptr};
  planning::PlanResult result = planner_.plan(snapshot_, library_, request);
  if (result.status != planning::PlannerStatus::kNoSafePlan || config_.escape_collision_radius_m <= 0.0)
    return {std::move(result), &planner_.safeSet()};
  planning::PlanResult escape = escape_planner_.plan(snapshot_, library_, request);
  // One delta for both library updates (same stamp; the second saw the first's changes).
  planning::ViewLibraryDelta& d = escape.view_delta;
  d.upsert.insert(d.upsert.begin(), result.view_delta.upsert.begin(), result.view_delta.upsert.end());
  d.removed.insert(d.removed.begin(), result.view_delta.removed.begin(), result.view_delta.removed.end());
  if (d.seq == 0) d.seq = result.view_delta.seq;
  if (d.stamp_ns == 0) d.stamp_ns = result.view_delta.stamp_ns;
  return {std::move(escape), &escape_planner_.safeSet(), true};
}

void PlanningNode::watchStall(const Eigen::Vector3d& position_W, double yaw_rad, double now_s) {
  if (config_.stall_after_s <= 0.0) return;
  if (still_since_s_ < 0.0 || (position_W - still_W_).norm() > config_.stall_radius_m ||
      std::abs(std::remainder(yaw_rad - still_yaw_rad_, 2.0 * M_PI)) > config_.stall_yaw_rad) {  // moved (or starts watching)
    still_W_ = position_W;
    still_yaw_rad_ = yaw_rad;
    still_since_s_ = now_s;
    leave_.reset();
    return;
  }
  if (!leave_ && now_s - still_since_s_ >= config_.stall_after_s)
    leave_ = planning::LeaveRegion{still_W_, config_.stall_radius_m};
}

bool PlanningNode::settled(const Eigen::Vector3i& cell) const { return unresolved_.contains(packCell(cell)); }

ReplanOutcome PlanningNode::replan(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& position_W, double yaw_rad,
                                   double now_s, std::vector<Eigen::Vector3d> outside_frontiers_W) {
  position_W_ = position_W;
  yaw_rad_ = yaw_rad;
  // Short of its own plan: something stopped the body (docs/planning.md, "Bumper").
  stopped_ = plan_ && contacts_.observe(*plan_, position_W, now_s);
  if (stopped_ && config_.give_up_after_hits > 0 && contacts_.hitsAt(position_W) >= config_.give_up_after_hits)
    pinned_W_ = position_W;
  if (pinned_W_ && (*pinned_W_ - position_W).norm() > config_.bumper.stale_m) pinned_W_.reset();  // moved (e.g. put back)
  watchStall(position_W, yaw_rad, now_s);
  if (pending_) {
    Searched searched = pending_->result.get();
    planning::PlanResult& result = searched.result;
    const double start_s = pending_->start_s;
    const std::optional<planning::LeaveRegion> left = pending_->leave;
    pending_.reset();
    for (const planning::ViewLibraryDelta& delta : held_views_) library_.merge(delta);
    held_views_.clear();
    for (const TeamPlace& p : held_places_) graph_.addPlace(p.trail, p.order, p.position_W);
    held_places_.clear();
    std::vector<HeldFrame> frames = std::move(held_frames_);
    held_frames_.clear();
    for (const HeldFrame& f : frames) observe(f.image, f.body_W, f.now_s);
    // The search started from where the plan would be now; if the robot is elsewhere (it
    // collided), that plan is stale: plan again from the true state.
    const bool on_track =
        !stopped_ && (result.states.empty() || (result.states.front().position_m - position_W).norm() < kStalePlanM);
    if (on_track) return finish(std::move(searched), start_s, left);
    // Stale (the robot collided): publish the library's changes, plan from rest next tick.
    plan_.reset();
    views_ = library_.size();
    return ReplanOutcome{result.status, std::nullopt, std::move(result.view_delta), 0.0, 0.0, 0.0, {}, result.iterations};
  }
  if (pinned_W_) {  // stopped here again and again: nothing to search for, command nothing more
    Searched none;
    none.result.status = planning::PlannerStatus::kNoSafePlan;
    return finish(std::move(none), now_s, std::nullopt);
  }
  prepareSnapshot(grid, position_W);
  outside_frontiers_W_ = std::move(outside_frontiers_W);
  planning::ViewLibraryDelta taken = consumeVisitedViews(position_W, yaw_rad, now_s);
  views_ = library_.size();  // before a search starts: from then on the worker owns the library
  settleUnresolved({position_W, yaw_rad});
  // Stopped short of its plan, even close by: the plan no longer says where the body will be.
  if (config_.plan_ahead_s > 0.0 && plan_ && !stopped_ && replan_at_s_ > now_s + 1e-9) {
    if (const std::optional<motion::FlatState> start = plan_->evaluate(replan_at_s_)) {
      // Search on the worker from the state the current plan reaches at its action's end;
      // the worker owns planner_, library_ and snapshot_ until replan() takes the result.
      const double start_s = replan_at_s_;
      const std::uint64_t seed = seed_ + replans_++;
      pending_ = Pending{start_s,
                         std::async(std::launch::async,
                                    [this, s = *start, start_s, seed, leave = leave_] { return search(s, start_s, seed, leave); }),
                         leave_};
      ReplanOutcome out{planning::PlannerStatus::kPlanned, std::nullopt, std::move(taken), 0.0, 0.0, 0.0, {}, 0};
      out.pending = true;
      return out;
    }
  }
  const motion::FlatState start = startState(position_W, yaw_rad, now_s);
  Searched searched = search(start, now_s, seed_ + replans_++, leave_);
  planning::PlanResult& result = searched.result;
  // One delta for this instant: the views taken and Algorithm 1's changes (same stamp).
  planning::ViewLibraryDelta& delta = result.view_delta;
  delta.removed.insert(delta.removed.begin(), taken.removed.begin(), taken.removed.end());
  if (delta.seq == 0) delta.seq = taken.seq;
  if (delta.stamp_ns == 0) delta.stamp_ns = taken.stamp_ns;
  return finish(std::move(searched), now_s, leave_);
}

bool PlanningNode::planLeadsCloser(const planning::SafeSet& safe, double now_s) const {
  const double radius_m = safe.config().collision_radius_m;
  // Clearances are between cell centres: passing beside something changes them by up to a
  // cell without coming any closer, so only a cell's worth less counts as closer.
  const double closer_m = safe.clearance_m(position_W_).value_or(0.0) - snapshot_.resolution_m;
  for (double t = now_s; t <= plan_->endTime() + 1e-9; t += safe.config().sample_interval_s) {
    const std::optional<double> c = safe.clearance_m(plan_->evaluate(t)->position_m);
    if (!c || (*c < radius_m && *c < closer_m)) return true;
  }
  return false;
}

std::optional<Eigen::Vector3d> PlanningNode::retreatTarget() const {
  const auto free_max = static_cast<float>(config_.planner.safe_set.free_max_probability);
  // Still where something stopped it: straight back, away from all that could have done so.
  if (const std::optional<planning::ContactMap::Contact> contact = contacts_.at(position_W_))
    if (std::optional<Eigen::Vector3d> back = planning::contactBackOffTarget(
            contact->stop_W, contact->direction_W, snapshot_, config_.bumper.back_off_m, free_max))
      return back;
  if (config_.retreat_m <= 0.0) return std::nullopt;
  return planning::trailRetreatTarget(trail_W_, position_W_, snapshot_, config_.retreat_m, free_max, retreat_starts_W_);
}

ReplanOutcome PlanningNode::finish(Searched searched, double now_s, const std::optional<planning::LeaveRegion>& left) {
  planning::PlanResult& result = searched.result;
  views_ = library_.size();
  if (last_plan_s_ < 0.0) last_plan_s_ = now_s;
  ReplanOutcome out{result.status,         std::nullopt,           std::move(result.view_delta), result.reward,
                    result.information_nats, result.distance_gain_m, result.actions,                result.iterations};
  out.left = left;
  if (result.status == planning::PlannerStatus::kNothingToGain) {  // done: standing still is right
    still_since_s_ = -1.0;
    leave_.reset();
  }
  if (pinned_W_) {  // every way it tried from here was blocked: command nothing more
    out.stuck = true;
    out.pinned = true;
    replan_at_s_ = now_s + kDoneRecheckS;
    return out;
  }
  if (result.status == planning::PlannerStatus::kPlanned && !result.trajectory.empty()) {
    plan_ = result.trajectory;
    replan_at_s_ = result.execute_until_s;
    last_plan_s_ = now_s;
    retreat_starts_W_.clear();
    out.command = plan_;
    out.escape = searched.escape;
  } else {
    out.stuck = result.status != planning::PlannerStatus::kNothingToGain && config_.give_up_after_s > 0.0 &&
                now_s - last_plan_s_ >= config_.give_up_after_s;
    // Nothing safe ahead and not flying (or knocked off) a plan: back off along the trail.
    const std::optional<motion::FlatState> on_plan = onPlan(now_s);
    const bool flying = on_plan && now_s < plan_->endTime();
    if (result.status == planning::PlannerStatus::kNoSafePlan && !flying && !out.stuck) {
      if (const std::optional<Eigen::Vector3d> target = retreatTarget()) {
        retreat_starts_W_.push_back(position_W_);
        plan_ = planning::restToRest(position_W_, *target, yaw_rad_, now_s, config_.retreat_duration_s);
        replan_at_s_ = plan_->endTime();
        out.command = plan_;
        out.retreat = true;
        return out;
      }
    }
    // Flying without a new plan: the rest of the plan was never confirmed by the robot's own
    // evidence (only its first action was), so stop, along the braking path that action was
    // confirmed with. Without that confirmation: stop when nothing is safe from here and the
    // plan now leads closer to what the map shows, rather than fly on into it.
    const bool unconfirmed = config_.confirm_with_own_evidence;
    if (flying && !out.stuck &&
        (unconfirmed || (result.status == planning::PlannerStatus::kNoSafePlan && searched.safe &&
                         planLeadsCloser(*searched.safe, now_s)))) {
      plan_ = planning::brakeToRest(*on_plan, now_s, config_.planner.primitives.max_acceleration_mps2);
      replan_at_s_ = now_s + kRetryS;
      out.command = plan_;
      out.brake = true;
      return out;
    }
    // No new plan: keep executing the last safe one (it ends at rest) and try again soon.
    replan_at_s_ = now_s + (result.status == planning::PlannerStatus::kNothingToGain ? kDoneRecheckS : kRetryS);
  }
  return out;
}

}  // namespace murmur::robot_agent
