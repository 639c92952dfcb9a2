#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "monitor/app/frame_backlog.h"

namespace murmur::monitor {
namespace {

dds::SensorFrame frame(int robot, int tick) {
  dds::SensorFrame f;
  f.robot = static_cast<std::uint16_t>(robot);
  f.tick = static_cast<std::uint32_t>(tick);
  f.stamp_ns = static_cast<std::uint64_t>(tick) * 100'000'000ULL;  // 10 Hz
  f.camera = sensor::PinholeCamera{8, 6, 4.0, 4.0, 4.0, 3.0, 3.0};
  f.depth_mm.assign(48, 1500);  // a wall 1.5 m ahead (camera z along +x of nothing: identity pose, z forward)
  return f;
}

struct Fixture {
  EvaluationGrid grid{Eigen::AlignedBox3d(Eigen::Vector3d(-2, -2, -1), Eigen::Vector3d(2, 2, 3)), EvaluationGrid::Config{}};
  ExplorationMetrics metrics;
};

TEST(FrameBacklog, EvaluatesOldestFirstWhileTheCallerAllows) {
  Fixture fx;
  FrameBacklog backlog(fx.grid, fx.metrics, FrameBacklog::Config{16, 1});
  for (int t = 1; t <= 5; ++t) backlog.push(frame(1, t));
  EXPECT_EQ(backlog.evaluate([] { return false; }), 0u);  // no time: nothing done, nothing lost
  EXPECT_EQ(backlog.pending(), 5u);
  int allowed = 3;
  EXPECT_EQ(backlog.evaluate([&] { return allowed-- > 0; }), 3u);
  EXPECT_EQ(backlog.pending(), 2u);
  ASSERT_EQ(fx.metrics.samples().size(), 1u);
  EXPECT_DOUBLE_EQ(fx.metrics.samples().back().sim_s, 0.3);  // stamped with the latest frame evaluated
  EXPECT_GT(fx.metrics.samples().back().entropy_reduction_bits, 0.0);
  backlog.evaluate([] { return true; });
  EXPECT_EQ(backlog.evaluated(), 5u);
  EXPECT_EQ(backlog.dropped(), 0u);
}

TEST(FrameBacklog, AFullQueueDropsTheOldestAndTheStrideSkipsPerRobot) {
  Fixture fx;
  FrameBacklog full(fx.grid, fx.metrics, FrameBacklog::Config{4, 1});
  for (int t = 1; t <= 10; ++t) full.push(frame(1, t));
  EXPECT_EQ(full.pending(), 4u);
  EXPECT_EQ(full.dropped(), 6u);
  full.dropAll();
  EXPECT_EQ(full.dropped(), 10u);

  FrameBacklog reduced(fx.grid, fx.metrics, FrameBacklog::Config{100, 3});
  for (int t = 0; t < 9; ++t)
    for (int r : {1, 2}) reduced.push(frame(r, t));
  EXPECT_EQ(reduced.pending(), 6u);   // frames 0, 3, 6 of each robot
  EXPECT_EQ(reduced.skipped(), 12u);
}

TEST(FrameBacklog, CountsEachFramesNewCellsIntoTheCoverageWithASamplePerBatch) {
  Fixture fx;
  const CellLattice lattice = fx.grid.lattice();
  // Every cell of the grid reachable: no triangles, the region is the grid's box.
  std::optional<ReachableVolume> all = ReachableVolume::compute(scene::TriangleMesh{}, lattice, fx.grid.cellBounds_W(),
                                                                std::vector<Eigen::Vector3d>{Eigen::Vector3d::Zero()}, {});
  ASSERT_TRUE(all);
  ASSERT_EQ(all->cellCount(), lattice.cellCount());
  CoverageMetrics coverage;
  coverage.setReachable(std::move(*all));
  FrameBacklog backlog(fx.grid, fx.metrics, FrameBacklog::Config{16, 1}, &coverage);
  for (int t = 1; t <= 4; ++t) backlog.push(frame(1, t));
  int allowed = 2;
  backlog.evaluate([&] { return allowed-- > 0; });
  backlog.evaluate([] { return true; });
  ASSERT_EQ(coverage.samples().size(), 2u);
  EXPECT_DOUBLE_EQ(coverage.samples()[0].sim_s, 0.2);
  EXPECT_DOUBLE_EQ(coverage.samples()[1].sim_s, 0.4);
  EXPECT_EQ(coverage.observedCells(), fx.grid.knownCellCount());  // every known cell is reachable here
}

}  // namespace
}  // namespace murmur::monitor
