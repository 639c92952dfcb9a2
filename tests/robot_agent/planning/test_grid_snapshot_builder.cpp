#include <cmath>
#include <gtest/gtest.h>

#include <random>

#include "robot_agent/planning/exploration_planner.h"
#include "robot_agent/planning/grid_snapshot_builder.h"

namespace murmur::planning {
namespace {

// A small grid with random beams integrated, moved so that its ring offset is non-zero on
// every axis, then more beams.
mapping::OccupancyGrid movedGrid() {
  mapping::OccupancyGrid::Config c;
  c.size_x_cells = 24;
  c.size_y_cells = 20;
  c.size_z_cells = 12;
  mapping::OccupancyGrid grid(c, Eigen::Vector3f(1.0F, 1.0F, 0.6F));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  const auto beams = [&](const Eigen::Vector3f& centre) {
    for (int b = 0; b < 400; ++b) {
      const Eigen::Vector3f end = centre + Eigen::Vector3f(u(rng), u(rng), 0.5F * u(rng)) * 1.2F;
      grid.integrateBeam(centre, end, b % 3 != 0);
    }
  };
  beams({1.0F, 1.0F, 0.6F});
  grid.moveTo({1.73F, 0.41F, 0.87F});
  beams({1.73F, 0.41F, 0.87F});
  return grid;
}

TEST(GridSnapshotBuilder, EqualsProbabilityAtEveryCellOfAMovedGrid) {
  const mapping::OccupancyGrid grid = movedGrid();
  // The ring offset (box min mod size) is non-zero on every axis.
  const Eigen::Vector3i size(grid.config().size_x_cells, grid.config().size_y_cells, grid.config().size_z_cells);
  for (int a = 0; a < 3; ++a) EXPECT_NE(((grid.box().min[a] % size[a]) + size[a]) % size[a], 0) << a;
  ASSERT_GT(grid.observedCellCount(), 100);

  const GridSnapshotBuilder builder(grid.config());
  const GridSnapshot snap = builder.build(grid);
  ASSERT_EQ(snap.dims, size);
  EXPECT_NEAR(snap.resolution_m, grid.config().resolution_m, 1e-12);
  int known = 0;
  for (std::int64_t i = 0; i < snap.size(); ++i) {
    const Eigen::Vector3i ijk = snap.unlinear(i);
    const Eigen::Vector3i cell = grid.box().min + ijk;
    EXPECT_EQ(snap.occupancy[static_cast<std::size_t>(i)], grid.probability(cell)) << cell.transpose();
    // The snapshot's geometry puts the cell where the grid does.
    const Eigen::Vector3d c_snap = snap.cellCenter_W(ijk);
    EXPECT_LT((c_snap - grid.cellCenter(cell).cast<double>()).norm(), 1e-5);
    known += snap.occupancy[static_cast<std::size_t>(i)] != 0.5F ? 1 : 0;
  }
  EXPECT_EQ(known, grid.observedCellCount());
}

TEST(GridSnapshotBuilder, FillReusesTheSnapshotAndFollowsTheBox) {
  mapping::OccupancyGrid grid = movedGrid();
  const GridSnapshotBuilder builder(grid.config());
  GridSnapshot snap = builder.build(grid);
  grid.moveTo({-3.0F, 2.0F, 0.0F});
  builder.fill(grid, snap);
  EXPECT_LT((snap.origin_W - grid.box().min.cast<double>() * double{grid.config().resolution_m}).norm(), 1e-12);
  for (std::int64_t i = 0; i < snap.size(); i += 7)
    EXPECT_EQ(snap.occupancy[static_cast<std::size_t>(i)], grid.probability(grid.box().min + snap.unlinear(i)));
}

TEST(GridSnapshotBuilder, ClampThresholdsMakeClampedCellsKnown) {
  const mapping::OccupancyGrid::Config c;
  const ClampThresholds t = clampThresholds(c);
  const GridSnapshotBuilder builder(c);
  const float p_min = builder.probabilityOfRaw(static_cast<int>(c.min_log_odds * 1000.0F));
  const float p_max = builder.probabilityOfRaw(static_cast<int>(c.max_log_odds * 1000.0F));
  EXPECT_LE(double{p_min}, t.known_free_below);
  EXPECT_GE(double{p_max}, t.known_occupied_above);
  // One miss above the clamp is still uncertain.
  EXPECT_GT(double{builder.probabilityOfRaw(static_cast<int>((c.min_log_odds - c.miss_log_odds) * 1000.0F))},
            t.known_free_below);
}

// The planner's defaults decide a cell as the safe set does: free after two misses of the default
// grid (not one), occupied after one hit, and within the clamps.
TEST(GridSnapshotBuilder, PlannerKnownThresholdsMatchTheGridUpdates) {
  const mapping::OccupancyGrid::Config c;
  const GridSnapshotBuilder builder(c);
  const InformationReward::Config planner = ExplorationPlanner::Config::defaultInformation();
  const auto p = [&](float log_odds) { return double{builder.probabilityOfRaw(static_cast<int>(std::lround(log_odds * 1000.0F)))}; };
  EXPECT_LE(p(2.0F * c.miss_log_odds), planner.known_free_below);
  EXPECT_GT(p(c.miss_log_odds), planner.known_free_below);
  EXPECT_GE(p(c.hit_log_odds), planner.known_occupied_above);
  EXPECT_LT(p(0.0F), planner.known_occupied_above);
  EXPECT_DOUBLE_EQ(planner.known_free_below, ExplorationPlanner::Config{}.safe_set.free_max_probability);
  EXPECT_GE(planner.known_free_below, p(c.min_log_odds));
  EXPECT_LE(planner.known_occupied_above, p(c.max_log_odds));
}

}  // namespace
}  // namespace murmur::planning
