#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <unordered_set>
#include <vector>

#include "robot_agent/app/planning_section.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"
#include "robot_agent/planning/contact_map.h"
#include "robot_agent/planning/grid_snapshot.h"
#include "robot_agent/planning/grid_snapshot_builder.h"
#include "robot_agent/planning/information_reward.h"

namespace murmur::robot_agent {

/// The local grid as the planner sees it (GridSnapshot): what the body has occupied is free
/// (the launch site, the swept trail), outside the geofence is occupied, what the robot ran into
/// is occupied (ContactMap), and the cells its own views left uncertain stay settled as occupied
/// while they stay uncertain (settle_unresolved). Owns the trail and the settled cells. Not
/// thread-safe.
class PlannerView {
 public:
  PlannerView(const PlanningSection& config, const mapping::OccupancyGrid::Config& grid);

  /// Records the body at position_W (the launch site at the first call); true when it is a new
  /// trail place (moved more than 5 cm).
  bool follow(const Eigen::Vector3d& position_W);
  /// A fresh snapshot of `grid` as the planner sees it (its buffer is reused while no search
  /// holds the last one). `information` decides which settled cells are still uncertain.
  std::shared_ptr<planning::GridSnapshot> prepare(const mapping::OccupancyGrid& grid, const planning::ContactMap& contacts,
                                                  const planning::InformationReward& information);
  /// Settles (marks occupied, in `snapshot` and from now on) the cells listed in `uncertain`.
  void settle(planning::GridSnapshot& snapshot, const std::vector<std::int64_t>& uncertain);
  /// True when world cell `cell` is settled.
  bool settled(const Eigen::Vector3i& cell) const;

  const std::deque<Eigen::Vector3d>& trail() const { return trail_W_; }
  const std::optional<Eigen::Vector3d>& launch() const { return start_W_; }

 private:
  void carveKnownFree(planning::GridSnapshot& snapshot) const;

  PlanningSection config_;
  planning::GridSnapshotBuilder builder_;
  std::shared_ptr<planning::GridSnapshot> snapshot_;
  std::deque<Eigen::Vector3d> trail_W_;
  std::optional<Eigen::Vector3d> start_W_;
  std::unordered_set<std::int64_t> unresolved_;  ///< settled cells (packed world indices)
};

}  // namespace murmur::robot_agent
