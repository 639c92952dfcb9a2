#include "robot_agent/app/planning_node.h"

#include <algorithm>
#include <cmath>

namespace murmur::robot_agent {

namespace {
/// A plan whose start is this far from the true position is stale (the robot collided or
/// was moved): plan from rest at the true position instead.
constexpr double kStalePlanM = 0.05;
constexpr float kKnownFreeProbability = 0.12F;  // the mapping grid's free clamp
}  // namespace

PlanningNode::PlanningNode(const PlanningSection& config, const mapping::OccupancyGrid::Config& grid, std::uint16_t robot,
                           std::uint16_t incarnation, std::uint64_t seed)
    : config_(config),
      builder_(grid),
      planner_(config.planner),
      library_(config.planner.view_library, robot, incarnation),
      seed_(seed) {}

bool PlanningNode::dueAt(double now_s) const { return !plan_ || now_s + 1e-9 >= replan_at_s_ - config_.replan_margin_s; }

motion::FlatState PlanningNode::startState(const Eigen::Vector3d& position_W, double yaw_rad, double now_s) const {
  if (plan_) {
    if (std::optional<motion::FlatState> s = plan_->evaluate(now_s); s && (s->position_m - position_W).norm() < kStalePlanM) {
      s->position_m = position_W;  // the true position; velocity and acceleration from the plan
      return *s;
    }
  }
  motion::FlatState rest;
  rest.position_m = position_W;
  rest.yaw_rad = yaw_rad;
  return rest;
}

void PlanningNode::carveSphere(planning::GridSnapshot& snapshot, const Eigen::Vector3d& center_W, double radius_m) {
  const int cells = static_cast<int>(std::ceil(radius_m / snapshot.resolution_m));
  const Eigen::Vector3i c = snapshot.cellOf(center_W);
  for (int dz = -cells; dz <= cells; ++dz)
    for (int dy = -cells; dy <= cells; ++dy)
      for (int dx = -cells; dx <= cells; ++dx) {
        const Eigen::Vector3i ijk = c + Eigen::Vector3i(dx, dy, dz);
        if (!snapshot.contains(ijk) || (snapshot.cellCenter_W(ijk) - center_W).norm() > radius_m) continue;
        float& occ = snapshot.occupancy[static_cast<std::size_t>(snapshot.linear(ijk))];
        occ = std::min(occ, kKnownFreeProbability);
      }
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
  if (!config_.hasGeofence()) return;
  const auto inside = [&](int axis, int i) {
    const double c = snapshot.origin_W[axis] + (i + 0.5) * snapshot.resolution_m;
    return c >= config_.geofence_min_m[axis] && c <= config_.geofence_max_m[axis];
  };
  std::size_t index = 0;
  for (int z = 0; z < snapshot.dims.z(); ++z)
    for (int y = 0; y < snapshot.dims.y(); ++y) {
      const bool row_inside = inside(2, z) && inside(1, y);
      for (int x = 0; x < snapshot.dims.x(); ++x, ++index)
        if (!row_inside || !inside(0, x)) snapshot.occupancy[index] = 1.0F;
    }
}

ReplanOutcome PlanningNode::replan(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& position_W, double yaw_rad,
                                   double now_s) {
  if (!start_W_) start_W_ = position_W;
  if (trail_W_.empty() || (trail_W_.back() - position_W).norm() > 0.05) trail_W_.push_back(position_W);
  while (static_cast<int>(trail_W_.size()) > std::max(1, config_.trail_length)) trail_W_.pop_front();
  builder_.fill(grid, snapshot_);
  carveKnownFree(snapshot_);
  fenceOutside(snapshot_);
  const motion::FlatState start = startState(position_W, yaw_rad, now_s);
  planning::PlanResult result = planner_.plan(snapshot_, start, now_s, library_, seed_ + replans_++);
  ReplanOutcome out{result.status,         std::nullopt,           std::move(result.view_delta), result.reward,
                    result.information_nats, result.distance_gain_m, result.actions,                result.iterations};
  if (result.status == planning::PlannerStatus::kPlanned && !result.trajectory.empty()) {
    plan_ = result.trajectory;
    replan_at_s_ = result.execute_until_s;
    out.command = plan_;
  } else {
    // No new plan: keep executing the last safe one (it ends at rest) and try again soon.
    replan_at_s_ = now_s + 0.5;
  }
  return out;
}

}  // namespace murmur::robot_agent
