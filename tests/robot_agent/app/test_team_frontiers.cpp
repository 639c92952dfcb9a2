// E4 over the global grid: the team map's frontier clusters a robot plans towards. The cells
// its own planner settled (looked at, never resolved) are no frontier, so the robot is not
// drawn back to them; the geofence bounds the frontiers as it bounds the planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "robot_agent/app/planning_node.h"
#include "robot_agent/app/team_frontiers.h"
#include "robot_agent/fulldata/global_occupancy_grid.h"
#include "tests/support/fibonacci_sphere.h"

namespace murmur::robot_agent {
namespace {

constexpr int kSphereBeams = 20000;  // < 0.1 m apart at 2 m: every cell crossed

mapping::OccupancyGrid::Config gridConfig() {
  mapping::OccupancyGrid::Config c;
  c.size_x_cells = 100;
  c.size_y_cells = 100;
  c.size_z_cells = 40;
  return c;
}

// No-return beams from `origin` to a Fibonacci sphere of `radius_m`, into both grids.
void integrateMisses(mapping::OccupancyGrid& local, fulldata::GlobalOccupancyGrid& global, const Eigen::Vector3f& origin,
                     float radius_m, int repeats) {
  for (int r = 0; r < repeats; ++r)
    for (int i = 0; i < kSphereBeams; ++i) {
      const Eigen::Vector3f d = testing::fibonacciDirection(i, kSphereBeams);
      local.integrateBeam(origin, origin + radius_m * d, false);
      global.integrateBeam(origin, origin + radius_m * d, false);
    }
}

std::vector<Eigen::Vector3d> centroidsOf(const std::vector<fulldata::FrontierCluster>& clusters) {
  std::vector<Eigen::Vector3d> out;
  for (const fulldata::FrontierCluster& c : clusters) out.push_back(c.centroid_W);
  return out;
}

TEST(TeamFrontiers, CellsThePlannerSettledAreNoFrontierTheOthersStay) {
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  mapping::OccupancyGrid local(gridConfig(), center);
  fulldata::GlobalOccupancyGrid global(gridConfig(), fulldata::GlobalOccupancyGrid::Config{});
  integrateMisses(local, global, center, 2.0F, 3);  // a known-free ball of 2 m, unknown beyond
  PlanningSection s;
  s.planner.mcts.iterations = 50;
  PlanningNode node(s, gridConfig(), 1, 1, 7);
  TeamFrontiers team(gridConfig(), s, fulldata::GlobalOccupancyGrid::Config{});
  const fulldata::GlobalFrontiers::Settled settled = [&node](const Eigen::Vector3i& c) { return node.settled(c); };

  const std::vector<Eigen::Vector3i> before = team.frontiers().cells(global);
  EXPECT_EQ(team.centroids(global, node).size(), team.frontiers().clusters(global).size());  // nothing settled yet

  // Facing +x the view reaches the unknown beyond 2 m ahead, which nothing resolves: settled.
  node.replan(local, center.cast<double>(), 0.0, 0.0);
  const std::vector<Eigen::Vector3i> after = team.frontiers().cells(global, settled);
  const auto ahead = [](const std::vector<Eigen::Vector3i>& cells) {
    return std::count_if(cells.begin(), cells.end(), [](const Eigen::Vector3i& c) { return c.x() > 0; });
  };
  const auto behind = [](const std::vector<Eigen::Vector3i>& cells) {
    return std::count_if(cells.begin(), cells.end(), [](const Eigen::Vector3i& c) { return c.x() < -10; });
  };
  EXPECT_LT(ahead(after), ahead(before)) << "frontier cells the robot looked at and settled are gone";
  EXPECT_EQ(behind(after), behind(before)) << "behind the robot nothing changed";
  // The frontiers handed to the planner are those clusters.
  const std::vector<Eigen::Vector3d> expected = centroidsOf(team.frontiers().clusters(global, settled));
  const std::vector<Eigen::Vector3d> got = team.centroids(global, node);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], expected[i]) << i;
}

TEST(TeamFrontiers, TheGeofenceBoundsTheFrontiers) {
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  mapping::OccupancyGrid local(gridConfig(), center);
  fulldata::GlobalOccupancyGrid global(gridConfig(), fulldata::GlobalOccupancyGrid::Config{});
  integrateMisses(local, global, center, 2.0F, 3);
  PlanningSection s;
  s.geofence_min_m = Eigen::Vector3d(-0.5, -5.0, 0.0);
  s.geofence_max_m = Eigen::Vector3d(5.0, 5.0, 5.0);
  const PlanningNode node(s, gridConfig(), 1, 1, 7);
  TeamFrontiers team(gridConfig(), s, fulldata::GlobalOccupancyGrid::Config{});
  const std::vector<Eigen::Vector3d> fenced = team.centroids(global, node);
  ASSERT_FALSE(fenced.empty());
  for (const Eigen::Vector3d& p : fenced) EXPECT_GE(p.x(), -0.5 - 1e-9) << p.transpose();
  EXPECT_EQ(team.frontiers().region().min.x(), -5);  // the first cell whose centre is inside (-0.45 m)
}

}  // namespace
}  // namespace murmur::robot_agent
