#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <vector>

#include "robot_agent/planning/distance_field.h"

namespace murmur::planning {
namespace {

constexpr double kFloatTol = 1e-4;  // metres: values are stored as float
constexpr double kInf = std::numeric_limits<double>::infinity();

// Oracle: Dijkstra on the 6-connected grid with step h (the l1 path length), same seeds.
std::vector<double> dijkstra(const GridSnapshot& g, const std::vector<std::uint8_t>& free,
                             const std::vector<DistanceField::Seed>& seeds) {
  std::vector<double> d(free.size(), kInf);
  using E = std::pair<double, std::int64_t>;
  std::priority_queue<E, std::vector<E>, std::greater<>> q;
  for (const auto& s : seeds) {
    if (free[static_cast<std::size_t>(s.index)] && s.distance_m < d[static_cast<std::size_t>(s.index)]) {
      d[static_cast<std::size_t>(s.index)] = s.distance_m;
      q.emplace(s.distance_m, s.index);
    }
  }
  const Eigen::Vector3i off[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  while (!q.empty()) {
    const auto [v, i] = q.top();
    q.pop();
    if (v > d[static_cast<std::size_t>(i)]) continue;
    for (const auto& o : off) {
      const Eigen::Vector3i nb = g.unlinear(i) + o;
      if (!g.contains(nb)) continue;
      const std::int64_t j = g.linear(nb);
      if (!free[static_cast<std::size_t>(j)]) continue;
      if (v + g.resolution_m < d[static_cast<std::size_t>(j)]) {
        d[static_cast<std::size_t>(j)] = v + g.resolution_m;
        q.emplace(v + g.resolution_m, j);
      }
    }
  }
  return d;
}

GridSnapshot geometry(const Eigen::Vector3i& dims) { return GridSnapshot::filled({0.5, -1.0, 0.0}, 0.1, dims, 0.0F); }

TEST(DistanceField, NeverExceedsDijkstraAndReachesTheSameCells) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 4; ++trial) {
    const GridSnapshot g = geometry({20, 18, 8});
    std::vector<std::uint8_t> free(static_cast<std::size_t>(g.size()));
    for (auto& f : free) f = (rng() % 100U) < 75U ? 1 : 0;
    std::vector<DistanceField::Seed> seeds;
    for (int s = 0; s < 3; ++s) seeds.push_back({static_cast<std::int64_t>(rng() % static_cast<unsigned>(g.size())), 0.05 * s});
    DistanceField field(DistanceField::Config{});
    field.solve(g, free, seeds);
    const std::vector<double> oracle = dijkstra(g, free, seeds);
    int reached = 0;
    for (std::int64_t i = 0; i < g.size(); ++i) {
      const double fmm = field.distanceAt(i), dij = oracle[static_cast<std::size_t>(i)];
      ASSERT_EQ(std::isinf(fmm), std::isinf(dij)) << "cell " << i;  // obstacles block both alike
      if (std::isinf(dij)) continue;
      ++reached;
      EXPECT_LE(fmm, dij + kFloatTol);
      EXPECT_GE(fmm, dij / 3.0 - kFloatTol);  // the l1 update loses at most a factor 3 (3 axes)
    }
    EXPECT_GT(reached, 100);
    for (const auto& s : seeds) {
      if (free[static_cast<std::size_t>(s.index)]) {
        EXPECT_LE(field.distanceAt(s.index), s.distance_m + kFloatTol);
      }
    }
  }
}

TEST(DistanceField, EqualsDijkstraWithoutObstaclesForPlaneAndAxisDistances) {
  const GridSnapshot g = geometry({16, 12, 10});
  const std::vector<std::uint8_t> free(static_cast<std::size_t>(g.size()), 1);
  // A plane of sources (the face x = 0): both give h * i everywhere.
  std::vector<DistanceField::Seed> plane;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 12; ++j) plane.push_back({g.linear({0, j, k}), 0.0});
  DistanceField field(DistanceField::Config{});
  field.solve(g, free, plane);
  const std::vector<double> oracle = dijkstra(g, free, plane);
  for (std::int64_t i = 0; i < g.size(); ++i) ASSERT_NEAR(field.distanceAt(i), oracle[static_cast<std::size_t>(i)], kFloatTol);
  // A point source: equal along the axes through it.
  const std::vector<DistanceField::Seed> point{{g.linear({5, 6, 4}), 0.0}};
  field.solve(g, free, point);
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(field.distanceAt(g.linear({i, 6, 4})), 0.1 * std::abs(i - 5), kFloatTol);
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(field.distanceAt(g.linear({5, 6, k})), 0.1 * std::abs(k - 4), kFloatTol);
}

TEST(DistanceField, IncreasesAwayFromSourcesAndEveryCellHasADescentNeighbour) {
  const GridSnapshot g = geometry({20, 20, 6});
  std::vector<std::uint8_t> free(static_cast<std::size_t>(g.size()), 1);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 15; ++j) free[static_cast<std::size_t>(g.linear({10, j, k}))] = 0;  // a wall with a gap
  const std::vector<DistanceField::Seed> src{{g.linear({3, 3, 2}), 0.0}};
  DistanceField field(DistanceField::Config{});
  field.solve(g, free, src);
  for (int r = 1; r < 6; ++r) {
    EXPECT_GT(field.distanceAt(g.linear({3 + r, 3 + r, 2})), field.distanceAt(g.linear({2 + r, 2 + r, 2})));
    EXPECT_GT(field.distanceAt(g.linear({3 + r, 3, 2 + (r % 4)})), field.distanceAt(g.linear({2 + r, 3, 2 + (r % 4)})) - kFloatTol);
  }
  const Eigen::Vector3i off[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  for (std::int64_t i = 0; i < g.size(); ++i) {
    if (!free[static_cast<std::size_t>(i)] || i == src[0].index) continue;
    double lowest = kInf;
    for (const auto& o : off) {
      const Eigen::Vector3i nb = g.unlinear(i) + o;
      if (g.contains(nb)) lowest = std::min(lowest, field.distanceAt(g.linear(nb)));
    }
    EXPECT_LT(lowest, field.distanceAt(i)) << "cell " << i;
  }
  // The wall forces a detour: behind it, d exceeds the straight-line l1-free bound.
  DistanceField open(DistanceField::Config{});
  open.solve(g, std::vector<std::uint8_t>(free.size(), 1), src);
  EXPECT_GT(field.distanceAt(g.linear({12, 3, 2})), open.distanceAt(g.linear({12, 3, 2})) + 1.0);
}

TEST(DistanceField, ViewSourcesAndBoundaryValuesAreHonoured) {
  const GridSnapshot g = geometry({20, 20, 10});  // box x in [0.5, 2.5], y in [-1, 1], z in [0, 1]
  const std::vector<std::uint8_t> free(static_cast<std::size_t>(g.size()), 1);
  DistanceField::Config c;
  c.boundary_distance_scale = 1.5;
  DistanceField field(c);
  // Only a view outside, 3 m beyond the +x face: boundary cells start at 1.5 x distance.
  const std::vector<Eigen::Vector3d> outside{{5.5, 0.05, 0.55}};
  const DistanceField::Stats stats = field.compute(g, free, outside);
  EXPECT_EQ(stats.interior_sources, 0);
  EXPECT_EQ(stats.outside_views, 1);
  EXPECT_EQ(stats.boundary_seeds, g.size() - 18 * 18 * 8);
  const Eigen::Vector3i nearest(19, 10, 5);
  EXPECT_NEAR(field.distanceAt(g.linear(nearest)), 1.5 * (outside[0] - g.cellCenter_W(nearest)).norm(), kFloatTol);
  for (int i = 0; i < 19; ++i)  // decreasing towards the face nearest the view
    EXPECT_GT(field.distanceAt(g.linear({i, 10, 5})), field.distanceAt(g.linear({i + 1, 10, 5})));
  // Adding a view inside makes its cell a zero source, and the reward follows d.
  const std::vector<Eigen::Vector3d> both{outside[0], {1.05, 0.05, 0.55}};
  const DistanceField::Stats stats2 = field.compute(g, free, both);
  EXPECT_EQ(stats2.interior_sources, 1);
  EXPECT_EQ(field.distance_m({1.05, 0.05, 0.55}), 0.0);
  const Eigen::Vector3d far(2.3, 0.05, 0.55), near(1.5, 0.05, 0.55);
  EXPECT_NEAR(field.reward(far, near), field.distance_m(far) - field.distance_m(near), kFloatTol);
  EXPECT_EQ(field.reward(near, far), 0.0);
  EXPECT_EQ(field.reward(near, {9.0, 9.0, 9.0}), 0.0);  // outside: no reward
  // progress() from a looked-up d0 is the same reward; an unreached start gives none.
  EXPECT_EQ(field.progress(field.distance_m(far), near), field.reward(far, near));
  EXPECT_EQ(field.progress(field.distance_m(near), far), 0.0);
  EXPECT_EQ(field.progress(field.distance_m({9.0, 9.0, 9.0}), near), 0.0);
}

TEST(DistanceField, FrontierCellsAreFreeCellsNextToUnknown) {
  GridSnapshot g = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {8, 8, 4}, 0.1F);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 8; ++j) g.occupancy[static_cast<std::size_t>(g.linear({7, j, k}))] = 0.5F;
  std::vector<std::uint8_t> free(static_cast<std::size_t>(g.size()));
  for (std::size_t i = 0; i < free.size(); ++i) free[i] = g.occupancy[i] < 0.35F;
  const std::vector<std::int64_t> f = frontierCells(g, free, 0.05);
  EXPECT_EQ(f.size(), 32U);
  for (std::int64_t i : f) EXPECT_EQ(g.unlinear(i).x(), 6);
}

}  // namespace
}  // namespace murmur::planning
