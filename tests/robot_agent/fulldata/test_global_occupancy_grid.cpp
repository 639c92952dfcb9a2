// The global grid against the project's sliding OccupancyGrid integrating the same beams
// (the oracle), and the local cut against the global grid's region.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "robot_agent/fulldata/global_occupancy_grid.h"
#include "robot_agent/fulldata/local_grid_cut.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"

namespace murmur::fulldata {
namespace {

struct Frame {
  Eigen::Vector3f origin_W;
  std::vector<Eigen::Vector3f> ends_W;
  std::vector<std::uint8_t> in_range;
  mapping::BeamBatch view() const { return {origin_W, ends_W, in_range}; }
};

// Beams from an origin near `center` to points within `reach` (x, y) and `reach_z` (z).
Frame randomFrame(std::mt19937& rng, const Eigen::Vector3f& center, float reach, float reach_z, int beams) {
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  std::bernoulli_distribution returns(0.8);
  Frame f;
  f.origin_W = center + Eigen::Vector3f(2.0F * u(rng), 2.0F * u(rng), 0.8F * u(rng));
  for (int i = 0; i < beams; ++i) {
    f.ends_W.push_back(center + Eigen::Vector3f(reach * u(rng), reach * u(rng), reach_z * u(rng)));
    f.in_range.push_back(returns(rng) ? 1 : 0);
  }
  return f;
}

mapping::OccupancyGrid::Config smallGrid() {
  mapping::OccupancyGrid::Config c;
  c.size_x_cells = 96;
  c.size_y_cells = 80;
  c.size_z_cells = 40;
  return c;
}

TEST(GlobalOccupancyGrid, EqualsTheSlidingGridOnTheSameBeams) {
  const mapping::OccupancyGrid::Config config = smallGrid();
  mapping::OccupancyGrid oracle(config, Eigen::Vector3f(0.3F, -0.2F, 0.1F));
  GlobalOccupancyGrid global(config, GlobalOccupancyGrid::Config{});
  std::mt19937 rng(11);
  // Every beam inside the oracle's box ([-4.5, 5.1) x [-4.2, 3.8) x [-1.9, 2.1) m): both walk the same cells.
  for (int k = 0; k < 40; ++k) {
    const Frame f = randomFrame(rng, Eigen::Vector3f::Zero(), 3.5F, 1.6F, 300);
    if (k % 3 == 2) {
      for (std::size_t i = 0; i < f.ends_W.size(); ++i) {
        oracle.integrateBeam(f.origin_W, f.ends_W[i], f.in_range[i] != 0);
        global.integrateBeam(f.origin_W, f.ends_W[i], f.in_range[i] != 0);
      }
    } else {
      oracle.integrate(f.view());
      global.integrate(f.view());
    }
  }
  long long differing = 0;
  const geometry::CellBox& box = oracle.box();
  Eigen::Vector3i c;
  for (c.z() = box.min.z(); c.z() < box.max.z(); ++c.z())
    for (c.y() = box.min.y(); c.y() < box.max.y(); ++c.y())
      for (c.x() = box.min.x(); c.x() < box.max.x(); ++c.x()) differing += oracle.rawLogOdds(c) != global.rawLogOdds(c);
  EXPECT_EQ(differing, 0);
  EXPECT_GT(oracle.observedCellCount(), 10000);
  EXPECT_EQ(global.observedCellCount(), oracle.observedCellCount());
  std::vector<std::int16_t> copy;
  global.copyBox(box, copy);
  std::size_t i = 0;
  long long copy_differs = 0;
  for (c.z() = box.min.z(); c.z() < box.max.z(); ++c.z())
    for (c.y() = box.min.y(); c.y() < box.max.y(); ++c.y())
      for (c.x() = box.min.x(); c.x() < box.max.x(); ++c.x(), ++i) copy_differs += copy[i] != oracle.rawLogOdds(c);
  EXPECT_EQ(copy_differs, 0);
}

TEST(GlobalOccupancyGrid, NothingOutsideTheBoundsIsStored) {
  GlobalOccupancyGrid::Config bounds;
  bounds.bounds_min_m = Eigen::Vector3d(-1.0, -1.0, -1.0);
  bounds.bounds_max_m = Eigen::Vector3d(1.0, 1.0, 1.0);
  GlobalOccupancyGrid global(smallGrid(), bounds);
  EXPECT_FALSE(global.integrateBeam(Eigen::Vector3f(5, 5, 5), Eigen::Vector3f(6, 5, 5), true));
  EXPECT_TRUE(global.integrateBeam(Eigen::Vector3f(0.05F, 0.05F, 0.05F), Eigen::Vector3f(3.0F, 0.05F, 0.05F), true));
  EXPECT_EQ(global.observedCellCount(), 10);  // 0 .. 0.95 m at 0.1 m, no hit beyond the bounds
  EXPECT_LT(global.rawLogOdds(Eigen::Vector3i(9, 0, 0)), 0);
  EXPECT_EQ(global.rawLogOdds(Eigen::Vector3i(10, 0, 0)), 0);
}

// Largest share of a cut's cells that may differ from the global grid: only the measure-zero
// entry cases of clipped walks (voxel_traversal.h) can make them differ.
constexpr double kMaxCutMismatchFraction = 1e-5;

TEST(LocalGridCut, EqualsTheGlobalRegionAfterMovesAndBeams) {
  const mapping::OccupancyGrid::Config config = smallGrid();
  GlobalOccupancyGrid global(config, GlobalOccupancyGrid::Config{});
  LocalGridCut cut(config);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> step(-1.2F, 1.2F);
  Eigen::Vector3f robot_W = Eigen::Vector3f::Zero();
  long long compared = 0;
  long long differing = 0;
  long long refilled = 0;
  for (int k = 0; k < 30; ++k) {
    // Mostly small moves; twice a jump beyond the box (everything refilled), then back.
    if (k == 12) robot_W += Eigen::Vector3f(30.0F, 0.0F, 0.0F);
    else if (k == 18) robot_W -= Eigen::Vector3f(29.0F, 0.5F, 0.0F);
    else robot_W += Eigen::Vector3f(step(rng), step(rng), 0.3F * step(rng));
    const CutMoveStats moved = cut.moveTo(robot_W, global);
    refilled += moved.cells_refilled;
    EXPECT_EQ(moved.unreachable, 0);
    // Own frame (beams also leave the box) and a teammate's frame partly outside it.
    const Frame own = randomFrame(rng, robot_W, 7.0F, 2.5F, 250);
    global.integrate(own.view());
    cut.integrate(own.view());
    const Frame remote = randomFrame(rng, robot_W + Eigen::Vector3f(6.0F, 3.0F, 0.0F), 6.0F, 2.0F, 250);
    global.integrate(remote.view());
    cut.integrate(remote.view());
    const geometry::CellBox& box = cut.grid().box();
    Eigen::Vector3i c;
    for (c.z() = box.min.z(); c.z() < box.max.z(); ++c.z())
      for (c.y() = box.min.y(); c.y() < box.max.y(); ++c.y())
        for (c.x() = box.min.x(); c.x() < box.max.x(); ++c.x()) {
          ++compared;
          differing += cut.grid().rawLogOdds(c) != global.rawLogOdds(c);
        }
  }
  EXPECT_GT(refilled, 50000);  // the moves did bring known cells back into the box
  EXPECT_LE(static_cast<double>(differing), kMaxCutMismatchFraction * static_cast<double>(compared));
}

TEST(LocalGridCut, EveryValueTheArithmeticProducesIsReachable) {
  const mapping::OccupancyGrid::Config config = smallGrid();
  LocalGridCut cut(config);
  // Values reached by random hit/miss sequences from unknown, clamped as the grid does.
  std::mt19937 rng(3);
  std::bernoulli_distribution hit(0.4);
  for (int trial = 0; trial < 2000; ++trial) {
    int q = 0;
    const int n = 1 + trial % 25;
    for (int i = 0; i < n; ++i) q = std::clamp(q + (hit(rng) ? 850 : -400), -2000, 3500);
    EXPECT_GE(cut.updatesToReach(q), 0) << q;
  }
  EXPECT_EQ(cut.updatesToReach(0), 0);
  EXPECT_EQ(cut.updatesToReach(850), 1);
  EXPECT_EQ(cut.updatesToReach(-2000), 5);
  EXPECT_EQ(cut.updatesToReach(1), -1);  // not a multiple the arithmetic can produce
}

}  // namespace
}  // namespace murmur::fulldata
