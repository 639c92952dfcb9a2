#include "robot_agent/app/team_frontiers.h"

namespace murmur::robot_agent {

fulldata::GlobalFrontiers::Config TeamFrontiers::rulesOf(const PlanningSection& planning,
                                                         const fulldata::GlobalOccupancyGrid::Config& global) {
  fulldata::GlobalFrontiers::Config c;
  c.region_min_m = planning.hasGeofence() ? planning.geofence_min_m : global.bounds_min_m;
  c.region_max_m = planning.hasGeofence() ? planning.geofence_max_m : global.bounds_max_m;
  c.free_max_probability = planning.planner.safe_set.free_max_probability;
  c.unknown_band = planning.planner.frontier_unknown_band;
  c.cluster_edge_m = kClusterEdgeM;
  return c;
}

TeamFrontiers::TeamFrontiers(const mapping::OccupancyGrid::Config& cells, const PlanningSection& planning,
                             const fulldata::GlobalOccupancyGrid::Config& global)
    : tracker_(fulldata::GlobalFrontiers(cells, rulesOf(planning, global))) {}

std::vector<Eigen::Vector3d> TeamFrontiers::centroids(const fulldata::GlobalOccupancyGrid& grid,
                                                      const PlanningNode& planner) {
  const fulldata::GlobalFrontiers::Settled settled = [&planner](const Eigen::Vector3i& cell) { return planner.settled(cell); };
  std::vector<Eigen::Vector3d> out;
  tracker_.update(grid);
  for (const fulldata::FrontierCluster& c : tracker_.clusters(settled)) out.push_back(c.centroid_W);
  return out;
}

}  // namespace murmur::robot_agent
