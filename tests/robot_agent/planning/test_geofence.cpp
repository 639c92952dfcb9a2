// planning::fenceOutside against a plain per-cell test of each cell centre.
#include <gtest/gtest.h>

#include "robot_agent/planning/geofence.h"

namespace murmur::planning {
namespace {

constexpr float kFree = 0.1F;

// Cell edges and centres are exact in binary at 0.25 m, so a bound on a centre is exactly on it.
GridSnapshot freeGrid() { return GridSnapshot::filled({-1.0, -0.5, 0.0}, 0.25, {12, 8, 6}, kFree); }

TEST(Geofence, CellsWhoseCentreIsOutsideTheClosedBoxAreOccupied) {
  GridSnapshot grid = freeGrid();
  const Eigen::Vector3d lo(-0.625, -0.3, 0.1), hi(0.375, 0.55, 0.9);  // lo.x and hi.x on cell centres
  fenceOutside(grid, lo, hi);
  long long inside = 0;
  for (std::int64_t i = 0; i < grid.size(); ++i) {
    const Eigen::Vector3d c = grid.cellCenter_W(grid.unlinear(i));
    const bool in = (c.array() >= lo.array()).all() && (c.array() <= hi.array()).all();
    EXPECT_EQ(grid.occupancy[static_cast<std::size_t>(i)], in ? kFree : 1.0F) << c.transpose();
    EXPECT_EQ(insideGeofence(grid, grid.unlinear(i), lo, hi), in) << c.transpose();
    inside += in ? 1 : 0;
  }
  EXPECT_EQ(inside, 5LL * 3 * 4);  // x -0.625..0.375 (5, both ends kept), y -0.125..0.375 (3), z 0.125..0.875 (4)
}

TEST(Geofence, MinAboveMaxIsNoFence) {
  GridSnapshot grid = freeGrid();
  const Eigen::Vector3d lo(1.0, 1.0, 1.0), hi(-1.0, -1.0, -1.0);
  EXPECT_FALSE(hasGeofence(lo, hi));
  fenceOutside(grid, lo, hi);
  for (const float p : grid.occupancy) EXPECT_EQ(p, kFree);
  EXPECT_TRUE(insideGeofence(grid, {0, 0, 0}, lo, hi));
}

}  // namespace
}  // namespace murmur::planning
