#pragma once

#include <vector>

#include <Eigen/Core>

#include "robot_agent/app/planning_node.h"
#include "robot_agent/fulldata/frontier_tracker.h"
#include "robot_agent/fulldata/global_frontiers.h"
#include "robot_agent/fulldata/global_occupancy_grid.h"

namespace murmur::robot_agent {

/// Baseline E4 over the team's map (Sec. VI): before each replan, the frontier clusters of the
/// full-data global grid, with the planner's own free and unknown thresholds, inside the
/// geofence (or the global grid's bounds without one), and the planner's settled cells
/// counting as known. The planner keeps those outside its local grid as boundary targets
/// (ExplorationPlanner::plan). Each call rescans only the blocks written since the last one
/// (fulldata::FrontierTracker), so its cost follows what changed, not the size of the map.
class TeamFrontiers {
 public:
  /// Frontier clustering in cubes of this edge (a handful of sources per room).
  static constexpr double kClusterEdgeM = 1.0;

  /// The frontier rules of `planning` over cells of `cells`, in `global`'s region.
  TeamFrontiers(const mapping::OccupancyGrid::Config& cells, const PlanningSection& planning,
                const fulldata::GlobalOccupancyGrid::Config& global);

  /// Centroids of the team map's frontier clusters, the cells `planner` settled counting as
  /// known (always the same `grid`: the tracker follows its changes).
  std::vector<Eigen::Vector3d> centroids(const fulldata::GlobalOccupancyGrid& grid, const PlanningNode& planner);
  /// The extraction's rules.
  const fulldata::GlobalFrontiers& frontiers() const { return tracker_.rules(); }

 private:
  static fulldata::GlobalFrontiers::Config rulesOf(const PlanningSection& planning,
                                                   const fulldata::GlobalOccupancyGrid::Config& global);

  fulldata::FrontierTracker tracker_;
};

}  // namespace murmur::robot_agent
