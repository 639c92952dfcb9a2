#include "robot_agent/app/planner_view.h"

#include <algorithm>

#include "robot_agent/planning/geofence.h"

namespace murmur::robot_agent {
namespace {

constexpr float kKnownFreeProbability = 0.12F;  // the mapping grid's free clamp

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
void carveSphere(planning::GridSnapshot& snapshot, const Eigen::Vector3d& center_W, double radius_m) {
  snapshot.forEachCellInBall(center_W, radius_m, [](float& p) { p = std::min(p, kKnownFreeProbability); });
}

}  // namespace

PlannerView::PlannerView(const PlanningSection& config, const mapping::OccupancyGrid::Config& grid)
    : config_(config), builder_(grid) {}

bool PlannerView::follow(const Eigen::Vector3d& position_W) {
  if (!start_W_) start_W_ = position_W;
  const bool moved = trail_W_.empty() || (trail_W_.back() - position_W).norm() > 0.05;
  if (moved) trail_W_.push_back(position_W);
  while (static_cast<int>(trail_W_.size()) > std::max(1, config_.trail_length)) trail_W_.pop_front();
  return moved;
}

void PlannerView::carveKnownFree(planning::GridSnapshot& snapshot) const {
  // What is free without having been seen: the launch site (robots are put down in a clear
  // spot) and the volume the body swept. The forward camera never sees right around the
  // robot, so without this the start is "unknown" and no plan is ever safe. Only true free
  // space may be carved: carving more lets the planner fly into what it never saw.
  if (start_W_) carveSphere(snapshot, *start_W_, config_.start_free_radius_m);
  for (const Eigen::Vector3d& p : trail_W_) carveSphere(snapshot, p, config_.trail_free_radius_m);
}

std::shared_ptr<planning::GridSnapshot> PlannerView::prepare(const mapping::OccupancyGrid& grid,
                                                             const planning::ContactMap& contacts,
                                                             const planning::InformationReward& information) {
  if (!snapshot_ || snapshot_.use_count() > 1) snapshot_ = std::make_shared<planning::GridSnapshot>();
  planning::GridSnapshot& snapshot = *snapshot_;
  builder_.fill(grid, snapshot);
  carveKnownFree(snapshot);
  planning::fenceOutside(snapshot, config_.geofence_min_m, config_.geofence_max_m);
  contacts.apply(snapshot);
  const Eigen::Vector3i origin = (snapshot.origin_W / snapshot.resolution_m).array().round().cast<int>();
  // Only while still uncertain: a settled cell seen free since is free (and only uncertain
  // cells are settled, which the safe set avoids anyway, so safety never changes).
  for (const std::int64_t key : unresolved_)
    if (const Eigen::Vector3i ijk = unpackWorldCell(key) - origin; snapshot.contains(ijk)) {
      float& p = snapshot.occupancy[static_cast<std::size_t>(snapshot.linear(ijk))];
      if (const double o = information.rewardOccupancy(p); o > 0.0 && o < 1.0) p = 1.0F;
    }
  return snapshot_;
}

void PlannerView::settle(planning::GridSnapshot& snapshot, const std::vector<std::int64_t>& uncertain) {
  for (const std::int64_t index : uncertain) {
    snapshot.occupancy[static_cast<std::size_t>(index)] = 1.0F;
    unresolved_.insert(packWorldCell(snapshot, snapshot.unlinear(index)));
  }
}

bool PlannerView::settled(const Eigen::Vector3i& cell) const { return unresolved_.contains(packCell(cell)); }

}  // namespace murmur::robot_agent
