// The incremental frontier tracker against GlobalFrontiers' full pass (itself checked against
// a brute-force scan in test_global_frontiers.cpp) after every change of a growing grid.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "robot_agent/fulldata/frontier_tracker.h"
#include "robot_agent/fulldata/global_frontiers.h"
#include "robot_agent/fulldata/global_occupancy_grid.h"

namespace murmur::fulldata {
namespace {

// One frame of beams from `origin` to random ends within `reach` of it (returns 80 %).
mapping::BeamBatch randomFrame(std::mt19937& rng, const Eigen::Vector3f& origin, float reach, std::vector<Eigen::Vector3f>& ends,
                               std::vector<std::uint8_t>& in_range) {
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  std::bernoulli_distribution returns(0.8);
  ends.clear();
  in_range.clear();
  for (int i = 0; i < 150; ++i) {
    ends.push_back(origin + Eigen::Vector3f(reach * u(rng), reach * u(rng), 0.5F * reach * u(rng)));
    in_range.push_back(returns(rng) ? 1 : 0);
  }
  return mapping::BeamBatch{origin, ends, in_range};
}

void expectSameClusters(const std::vector<FrontierCluster>& got, const std::vector<FrontierCluster>& expected) {
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].cells, expected[i].cells) << i;
    EXPECT_EQ(got[i].centroid_W, expected[i].centroid_W) << i;  // same cells, same order: bit for bit
  }
}

// A robot flies on through new space (blocks are added) and back through old space (blocks
// change again); after each frame the tracker equals a full pass, with and without settled
// cells, and it rescans only the blocks the frame wrote and their neighbours.
TEST(FrontierTracker, EqualsTheFullPassAfterEveryFrameAndRescansOnlyWhatChanged) {
  const mapping::OccupancyGrid::Config cells;
  GlobalOccupancyGrid global(cells, GlobalOccupancyGrid::Config{});
  GlobalFrontiers::Config config;
  config.region_min_m = Eigen::Vector3d(-6.03, -4.5, -1.2);  // cuts through blocks and known space
  config.region_max_m = Eigen::Vector3d(9.17, 4.4, 1.5);
  const GlobalFrontiers full(cells, config);
  FrontierTracker tracker(full);
  const GlobalFrontiers::Settled settled = [](const Eigen::Vector3i& c) { return (c.x() + 2 * c.y() + c.z()) % 4 == 0; };
  std::mt19937 rng(5);
  std::vector<Eigen::Vector3f> ends;
  std::vector<std::uint8_t> in_range;
  std::size_t most_frontier_cells = 0;
  for (int k = 0; k < 40; ++k) {
    const float x = k < 25 ? -5.0F + 0.5F * static_cast<float>(k) : 7.5F - 0.6F * static_cast<float>(k - 25);
    const Eigen::Vector3f origin(x, 0.3F * static_cast<float>(k % 5) - 0.6F, 0.2F);
    std::vector<std::uint64_t> before;
    global.forEachBlockVersion([&](const Eigen::Vector3i&, std::uint64_t v) { before.push_back(v); });
    global.integrate(randomFrame(rng, origin, 2.5F, ends, in_range));
    const FrontierTracker::UpdateStats stats = tracker.update(global);
    EXPECT_EQ(stats.blocks, global.blockCount());
    EXPECT_GT(stats.blocks_changed, 0U);
    EXPECT_LE(stats.blocks_rescanned, std::min(7 * stats.blocks_changed, global.blockCount())) << k;
    const std::vector<Eigen::Vector3i> expected = full.cells(global);
    ASSERT_EQ(tracker.cells(), expected) << "frame " << k;
    ASSERT_EQ(tracker.cells(settled), full.cells(global, settled)) << "frame " << k;
    expectSameClusters(tracker.clusters(settled), full.clusters(global, settled));
    most_frontier_cells = std::max(most_frontier_cells, expected.size());
  }
  EXPECT_GT(most_frontier_cells, 1000U);
  EXPECT_GT(global.blockCount(), 20U);  // the flight spans many blocks
  // Nothing written since: nothing rescanned, the same answer.
  const std::vector<Eigen::Vector3i> last = tracker.cells();
  const FrontierTracker::UpdateStats idle = tracker.update(global);
  EXPECT_EQ(idle.blocks_changed, 0U);
  EXPECT_EQ(idle.blocks_rescanned, 0U);
  EXPECT_EQ(tracker.cells(), last);
}

// A frame that writes one block far from the rest rescans that block alone, and its free
// cells' frontier status across the face to an unwritten block is exact.
TEST(FrontierTracker, AFrameInOneBlockRescansThatBlockAndAllocatedNeighboursOnly) {
  const mapping::OccupancyGrid::Config cells;
  GlobalOccupancyGrid global(cells, GlobalOccupancyGrid::Config{});
  const GlobalFrontiers full(cells, GlobalFrontiers::Config{});
  FrontierTracker tracker(full);
  std::mt19937 rng(9);
  std::vector<Eigen::Vector3f> ends;
  std::vector<std::uint8_t> in_range;
  global.integrate(randomFrame(rng, Eigen::Vector3f(0.0F, 0.0F, 0.0F), 3.0F, ends, in_range));
  tracker.update(global);
  const std::size_t blocks = global.blockCount();
  // One beam inside one block (cells 0.1 m, blocks 1.6 m: [19.2, 20.8) m): from (19.4, 19.4, 0.3) to (20.6, 19.7, 0.6).
  const Eigen::Vector3f far(19.4F, 19.4F, 0.3F);
  const std::vector<Eigen::Vector3f> one{Eigen::Vector3f(20.6F, 19.7F, 0.6F)};
  const std::vector<std::uint8_t> hit{1};
  global.integrate(mapping::BeamBatch{far, one, hit});
  ASSERT_EQ(global.blockCount(), blocks + 1);
  const FrontierTracker::UpdateStats stats = tracker.update(global);
  EXPECT_EQ(stats.blocks_changed, 1U);
  EXPECT_EQ(stats.blocks_rescanned, 1U);  // its six neighbours are not allocated
  EXPECT_EQ(tracker.cells(), full.cells(global));
}

}  // namespace
}  // namespace murmur::fulldata
