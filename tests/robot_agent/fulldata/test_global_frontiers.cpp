// Global frontiers (E4 over the team's map) against a brute-force scan of the global grid and
// against the planner's own frontier test on a snapshot of a sliding grid with the same beams.
#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "robot_agent/fulldata/global_frontiers.h"
#include "robot_agent/fulldata/global_occupancy_grid.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"
#include "robot_agent/planning/distance_field.h"
#include "robot_agent/planning/grid_snapshot_builder.h"

namespace murmur::fulldata {
namespace {

mapping::OccupancyGrid::Config smallGrid() {
  mapping::OccupancyGrid::Config c;
  c.size_x_cells = 96;
  c.size_y_cells = 80;
  c.size_z_cells = 40;
  return c;
}

// Frames of beams from near `center` (returns 80 %), into both grids when given.
void integrateRandomFrames(std::mt19937& rng, int frames, GlobalOccupancyGrid& global, mapping::OccupancyGrid* sliding) {
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  std::bernoulli_distribution returns(0.8);
  for (int k = 0; k < frames; ++k) {
    const Eigen::Vector3f origin(2.0F * u(rng), 2.0F * u(rng), 0.8F * u(rng));
    std::vector<Eigen::Vector3f> ends;
    std::vector<std::uint8_t> in_range;
    for (int i = 0; i < 200; ++i) {
      ends.emplace_back(3.5F * u(rng), 3.5F * u(rng), 1.6F * u(rng));
      in_range.push_back(returns(rng) ? 1 : 0);
    }
    const mapping::BeamBatch batch{origin, ends, in_range};
    global.integrate(batch);
    if (sliding) sliding->integrate(batch);
  }
}

auto zyx(const Eigen::Vector3i& c) { return std::make_tuple(c.z(), c.y(), c.x()); }

// The obvious scan: every region cell through rawLogOdds, the planner's float thresholds.
std::vector<Eigen::Vector3i> bruteForce(const GlobalOccupancyGrid& grid, const geometry::CellBox& region,
                                        const GlobalFrontiers::Config& config, const GlobalFrontiers::Settled& settled = {}) {
  const auto p = [&](const Eigen::Vector3i& c) {
    return 1.0F / (1.0F + std::exp(-static_cast<float>(grid.rawLogOdds(c)) / mapping::OccupancyGrid::kLogOddsScale));
  };
  const Eigen::Vector3i offsets[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  std::vector<Eigen::Vector3i> out;
  Eigen::Vector3i c;
  for (c.z() = region.min.z(); c.z() < region.max.z(); ++c.z())
    for (c.y() = region.min.y(); c.y() < region.max.y(); ++c.y())
      for (c.x() = region.min.x(); c.x() < region.max.x(); ++c.x()) {
        if (!(p(c) <= config.free_max_probability)) continue;
        for (const Eigen::Vector3i& o : offsets)
          if (region.contains(c + o) && std::abs(p(c + o) - 0.5) <= config.unknown_band && !(settled && settled(c + o))) {
            out.push_back(c);
            break;
          }
      }
  return out;
}

TEST(GlobalFrontiers, EqualTheBruteForceScanOfTheRegion) {
  const mapping::OccupancyGrid::Config cells = smallGrid();
  GlobalOccupancyGrid global(cells, GlobalOccupancyGrid::Config{});
  std::mt19937 rng(21);
  integrateRandomFrames(rng, 30, global, nullptr);
  GlobalFrontiers::Config config;
  config.region_min_m = Eigen::Vector3d(-2.97, -3.5, -1.0);  // cuts through blocks and known space
  config.region_max_m = Eigen::Vector3d(3.21, 2.6, 1.3);
  const GlobalFrontiers frontiers(cells, config);
  const std::vector<Eigen::Vector3i> expected = bruteForce(global, frontiers.region(), config);
  const std::vector<Eigen::Vector3i> got = frontiers.cells(global);
  EXPECT_GT(expected.size(), 500U);
  ASSERT_EQ(got.size(), expected.size());
  EXPECT_TRUE(std::equal(got.begin(), got.end(), expected.begin()));
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end(), [](const auto& a, const auto& b) { return zyx(a) < zyx(b); }));
  // Region cells are those whose centres lie within the region.
  const double res = static_cast<double>(cells.resolution_m);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE((frontiers.region().min[i] + 0.5) * res, config.region_min_m[i]);
    EXPECT_LT((frontiers.region().min[i] - 0.5) * res, config.region_min_m[i]);
    EXPECT_LE((frontiers.region().max[i] - 0.5) * res, config.region_max_m[i]);
    EXPECT_GT((frontiers.region().max[i] + 0.5) * res, config.region_max_m[i]);
  }
}

// The planner's settled cells (unknown cells it gave up on) count as known: a free cell whose
// only unknown neighbours are settled is no frontier, so E4 is not drawn back to them.
TEST(GlobalFrontiers, SettledUnknownCellsMakeNoFrontier) {
  const mapping::OccupancyGrid::Config cells = smallGrid();
  GlobalOccupancyGrid global(cells, GlobalOccupancyGrid::Config{});
  std::mt19937 rng(22);
  integrateRandomFrames(rng, 30, global, nullptr);
  GlobalFrontiers::Config config;
  config.region_min_m = Eigen::Vector3d(-4.0, -4.0, -2.0);  // around every beam
  config.region_max_m = Eigen::Vector3d(4.0, 4.0, 2.0);
  const GlobalFrontiers frontiers(cells, config);
  const GlobalFrontiers::Settled settled = [](const Eigen::Vector3i& c) { return (c.x() + c.y() + c.z()) % 3 == 0; };
  const std::vector<Eigen::Vector3i> all = frontiers.cells(global);
  const std::vector<Eigen::Vector3i> got = frontiers.cells(global, settled);
  std::vector<Eigen::Vector3i> expected = bruteForce(global, frontiers.region(), config, settled);
  std::sort(expected.begin(), expected.end(), [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) { return zyx(a) < zyx(b); });
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], expected[i]) << i;
  EXPECT_LT(got.size(), all.size());
  EXPECT_GT(got.size(), 0U);
  const GlobalFrontiers::Settled everything = [](const Eigen::Vector3i&) { return true; };
  EXPECT_TRUE(frontiers.clusters(global, everything).empty());
}

TEST(GlobalFrontiers, EqualThePlannersFrontiersOnTheLocalSnapshot) {
  const mapping::OccupancyGrid::Config cells = smallGrid();
  mapping::OccupancyGrid sliding(cells, Eigen::Vector3f(0.3F, -0.2F, 0.1F));
  GlobalOccupancyGrid global(cells, GlobalOccupancyGrid::Config{});
  std::mt19937 rng(4);
  integrateRandomFrames(rng, 30, global, &sliding);  // every beam inside the sliding box
  const planning::GridSnapshot snapshot = planning::GridSnapshotBuilder(cells).build(sliding);
  GlobalFrontiers::Config config;
  const double res = static_cast<double>(cells.resolution_m);
  config.region_min_m = sliding.box().min.cast<double>() * res;  // the snapshot's box
  config.region_max_m = sliding.box().max.cast<double>() * res;
  const GlobalFrontiers frontiers(cells, config);
  ASSERT_EQ(frontiers.region().min, sliding.box().min);
  ASSERT_EQ(frontiers.region().max, sliding.box().max);
  std::vector<std::uint8_t> free_mask(static_cast<std::size_t>(snapshot.size()));
  for (std::size_t i = 0; i < free_mask.size(); ++i)
    free_mask[i] = snapshot.occupancy[i] <= config.free_max_probability ? 1 : 0;
  std::vector<Eigen::Vector3i> planners;
  for (const std::int64_t i : planning::frontierCells(snapshot, free_mask, config.unknown_band))
    planners.push_back(snapshot.unlinear(i) + sliding.box().min);
  std::sort(planners.begin(), planners.end(), [](const auto& a, const auto& b) { return zyx(a) < zyx(b); });
  const std::vector<Eigen::Vector3i> got = frontiers.cells(global);
  EXPECT_GT(planners.size(), 500U);
  ASSERT_EQ(got.size(), planners.size());
  EXPECT_TRUE(std::equal(got.begin(), got.end(), planners.begin()));
}

TEST(GlobalFrontiers, ClustersHoldEveryFrontierCellInItsCube) {
  const mapping::OccupancyGrid::Config cells = smallGrid();
  GlobalOccupancyGrid global(cells, GlobalOccupancyGrid::Config{});
  std::mt19937 rng(8);
  integrateRandomFrames(rng, 20, global, nullptr);
  GlobalFrontiers::Config config;
  config.cluster_edge_m = 0.8;
  const GlobalFrontiers frontiers(cells, config);
  const std::vector<Eigen::Vector3i> all = frontiers.cells(global);
  const std::vector<FrontierCluster> clusters = frontiers.clusters(global);
  ASSERT_FALSE(clusters.empty());
  int total = 0;
  for (const FrontierCluster& c : clusters) {
    total += c.cells;
    // A centroid of cell centres of one cube lies in that cube (half a cell inside its faces).
    const Eigen::Vector3d cube = (c.centroid_W / config.cluster_edge_m).array().floor();
    const Eigen::Vector3d lo = cube * config.cluster_edge_m;
    EXPECT_TRUE(((c.centroid_W - lo).array() >= 0.0).all() && ((c.centroid_W - lo).array() < config.cluster_edge_m).all());
  }
  EXPECT_EQ(total, static_cast<int>(all.size()));
}

TEST(GlobalFrontiers, AnEmptyGridHasNoFrontierAndBadConfigsAreReported) {
  const GlobalOccupancyGrid global(smallGrid(), GlobalOccupancyGrid::Config{});
  EXPECT_TRUE(GlobalFrontiers(smallGrid(), GlobalFrontiers::Config{}).cells(global).empty());
  GlobalFrontiers::Config bad;
  bad.region_max_m = bad.region_min_m;
  bad.free_max_probability = 0.6;
  bad.unknown_band = -0.1;
  bad.cluster_edge_m = 0.0;
  config::Issues issues;
  bad.validate(issues);
  EXPECT_EQ(issues.all().size(), 4U);
  config::Issues none;
  GlobalFrontiers::Config{}.validate(none);
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace murmur::fulldata
