#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "robot_agent/planning/motion_primitives.h"
#include "robot_agent/planning/safe_set.h"

namespace murmur::planning {
namespace {

constexpr double kDistanceTol = 1e-5;  // float storage of metric distances

GridSnapshot randomGrid(std::uint32_t seed, const Eigen::Vector3i& dims, double obstacle_fraction) {
  GridSnapshot g = GridSnapshot::filled({-0.3, 0.2, 0.0}, 0.1, dims, 0.1F);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (float& p : g.occupancy) {
    const double r = u(rng);
    if (r < obstacle_fraction / 2) p = 0.9F;          // occupied
    else if (r < obstacle_fraction) p = 0.5F;         // unknown
    else p = static_cast<float>(0.3 * u(rng));        // free, below 0.35
  }
  return g;
}

// Brute force: distance between cell centres to the nearest obstacle cell, optionally with the
// outside of the grid as obstacle.
double bruteDistance(const GridSnapshot& g, const Eigen::Vector3i& c, double p_free, bool outside) {
  double best = std::numeric_limits<double>::infinity();
  for (std::int64_t i = 0; i < g.size(); ++i)
    if (g.occupancy[static_cast<std::size_t>(i)] > p_free) best = std::min(best, (g.unlinear(i) - c).cast<double>().norm());
  if (outside) {
    for (int a = 0; a < 3; ++a) best = std::min({best, double(c[a] + 1), double(g.dims[a] - c[a])});
  }
  return best * g.resolution_m;
}

TEST(SafeSet, SquaredEdtMatchesBruteForceOnRandomGrids) {
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    const Eigen::Vector3i dims(11, 9, 7);
    const GridSnapshot g = randomGrid(seed, dims, 0.02 + 0.05 * seed);
    std::vector<std::uint8_t> sites(g.occupancy.size());
    for (std::size_t i = 0; i < sites.size(); ++i) sites[i] = g.occupancy[i] > 0.35F;
    const std::vector<float> d2 = squaredEdt(sites, dims);
    for (std::int64_t i = 0; i < g.size(); ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (std::int64_t j = 0; j < g.size(); ++j)
        if (sites[static_cast<std::size_t>(j)]) best = std::min(best, (g.unlinear(i) - g.unlinear(j)).cast<double>().squaredNorm());
      ASSERT_EQ(d2[static_cast<std::size_t>(i)], static_cast<float>(best)) << "seed " << seed << " cell " << i;
    }
  }
}

// Brute force: distance from a point to the nearest obstacle cell centre.
double brutePointDistance(const GridSnapshot& g, const Eigen::Vector3d& p_W, double p_free) {
  double best = std::numeric_limits<double>::infinity();
  for (std::int64_t i = 0; i < g.size(); ++i)
    if (g.occupancy[static_cast<std::size_t>(i)] > p_free) best = std::min(best, (g.cellCenter_W(g.unlinear(i)) - p_W).norm());
  return best;
}

TEST(SafeSet, NearestSitesAreSitesAtTheTransformsDistance) {
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    const Eigen::Vector3i dims(11, 9, 7);
    const GridSnapshot g = randomGrid(seed, dims, 0.02 + 0.05 * seed);
    std::vector<std::uint8_t> sites(g.occupancy.size());
    for (std::size_t i = 0; i < sites.size(); ++i) sites[i] = g.occupancy[i] > 0.35F;
    std::vector<std::int32_t> nearest;
    const std::vector<float> d2 = squaredEdt(sites, dims, &nearest);
    for (std::int64_t i = 0; i < g.size(); ++i) {
      const std::int32_t packed = nearest[static_cast<std::size_t>(i)];
      const Eigen::Vector3i off((packed & 1023) - 512, ((packed >> 10) & 1023) - 512, ((packed >> 20) & 1023) - 512);
      const Eigen::Vector3i site = g.unlinear(i) + off;
      ASSERT_TRUE(g.contains(site));
      ASSERT_TRUE(sites[static_cast<std::size_t>(g.linear(site))]) << "seed " << seed << " cell " << i;
      ASSERT_EQ(static_cast<float>(off.cast<double>().squaredNorm()), d2[static_cast<std::size_t>(i)]);
    }
  }
}

// The look-up may miss the nearest centre only where two centres are nearly as near (a
// bisector): 1 point in 9,000 below, overstated by 0.019 m; the default collision radius keeps
// 0.033 m beyond the body and half a cell diagonal for it.
constexpr double kPointClearanceTol = 0.02;

TEST(SafeSet, PointClearanceMatchesTheNearestObstacleCentre) {
  SafeSet::Config c;
  c.truncation_m = 0.8;
  SafeSet safe(c);
  std::mt19937 rng(5);
  double worst_over = 0.0;
  int exact = 0, points = 0;
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const GridSnapshot g = randomGrid(20 + seed, {16, 14, 10}, 0.01 + 0.01 * seed);
    safe.update(g);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int t = 0; t < 3000; ++t) {
      const Eigen::Vector3d p = g.origin_W + Eigen::Vector3d(u(rng) * 1.6, u(rng) * 1.4, u(rng) * 1.0);
      const double expected = std::min(c.truncation_m, brutePointDistance(g, p, c.free_max_probability));
      const std::optional<double> got = safe.clearance_m(p);
      ASSERT_TRUE(got);
      ASSERT_GE(*got, expected - kDistanceTol) << "never below the true nearest centre";
      worst_over = std::max(worst_over, *got - expected);
      exact += std::abs(*got - expected) <= kDistanceTol ? 1 : 0;
      ++points;
      // keeps() agrees with clearance_m() on both sides of a threshold near the value.
      for (const double thr : {expected - 0.02, expected + 0.02})
        if (thr > 0.0 && thr < c.truncation_m - 0.1) EXPECT_EQ(safe.keeps(p, thr), *got >= thr);
    }
  }
  EXPECT_LE(worst_over, kPointClearanceTol);
  EXPECT_GE(exact, points * 99 / 100);
}

TEST(SafeSet, AWallFaceOnIsExactAcrossTheCell) {
  // A wall of cells at x index 0: across its cell, a point's clearance follows its distance to
  // the wall cell straight across (the cell-centre value alone errs by up to 0.05 m).
  SafeSet safe(SafeSet::Config{});
  GridSnapshot g = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {20, 10, 10}, 0.05F);
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j) g.occupancy[static_cast<std::size_t>(g.linear({0, j, k}))] = 0.9F;
  safe.update(g);
  for (const double x : {0.40, 0.43, 0.449, 0.451, 0.47, 0.499})
    EXPECT_NEAR(*safe.clearance_m({x, 0.55, 0.45}), x - 0.05, kDistanceTol) << x;
}

TEST(SafeSet, NoSitesGiveInfinity) {
  const std::vector<std::uint8_t> sites(60, 0);
  for (float v : squaredEdt(sites, {5, 4, 3})) EXPECT_TRUE(std::isinf(v));
}

TEST(SafeSet, TruncatedDistancesMatchBruteForceWithAndWithoutBoundary) {
  for (bool outside : {false, true}) {
    SafeSet::Config c;
    c.truncation_m = 0.35;
    c.boundary_is_obstacle = outside;
    SafeSet safe(c);
    const GridSnapshot g = randomGrid(11, {10, 8, 6}, 0.06);
    safe.update(g);
    for (std::int64_t i = 0; i < g.size(); ++i) {
      const double expected = std::min(c.truncation_m, bruteDistance(g, g.unlinear(i), c.free_max_probability, outside));
      ASSERT_NEAR(safe.distance_m(i), expected, kDistanceTol) << "cell " << i;
    }
  }
}

TEST(SafeSet, SegmentSafetyMatchesBruteForceSamples) {
  SafeSet::Config c;
  c.collision_radius_m = 0.25;
  SafeSet safe(c);
  GridSnapshot g = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {40, 40, 20}, 0.05F);
  // A pillar of occupied cells in the middle of free space.
  for (int k = 0; k < 20; ++k)
    for (int j = 18; j < 22; ++j)
      for (int i = 18; i < 22; ++i) g.occupancy[static_cast<std::size_t>(g.linear({i, j, k}))] = 0.95F;
  safe.update(g);
  const MotionPrimitiveLibrary lib{MotionPrimitiveLibrary::Config{}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.6, 3.4);
  int safe_count = 0, unsafe_count = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const motion::FlatState start = restState({u(rng), u(rng), 1.0}, u(rng) * 2.0);
    const auto seg = lib.segment(start, static_cast<int>(rng() % static_cast<std::uint32_t>(lib.size())), PrimitiveEnding::kStop);
    ASSERT_TRUE(seg);
    bool brute = true;
    const int n = static_cast<int>(std::ceil(seg->duration_s / c.sample_interval_s));
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector3d p = seg->evaluate(seg->duration_s * i / n).position_m;
      const auto idx = g.indexOf(p);
      if (!idx || brutePointDistance(g, p, c.free_max_probability) < c.collision_radius_m) brute = false;
    }
    EXPECT_EQ(safe.isSafe(*seg), brute) << "trial " << trial;
    (brute ? safe_count : unsafe_count)++;
  }
  EXPECT_GT(safe_count, 5);
  EXPECT_GT(unsafe_count, 5);
}

TEST(SafeSet, OutsideTheGridAndEmptyTrajectoriesAreUnsafe) {
  SafeSet safe(SafeSet::Config{});
  safe.update(GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {30, 30, 30}, 0.0F));
  EXPECT_TRUE(safe.isSafe(Eigen::Vector3d(1.5, 1.5, 1.5)));
  EXPECT_FALSE(safe.isSafe(Eigen::Vector3d(-0.01, 1.5, 1.5)));
  EXPECT_FALSE(safe.isSafe(Eigen::Vector3d(1.5, 1.5, 3.01)));
  EXPECT_FALSE(safe.isSafe(motion::PolyTrajectory{}));
  // Unknown cells are obstacles: a grid that is all unknown is nowhere safe.
  safe.update(GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {10, 10, 10}, 0.5F));
  EXPECT_FALSE(safe.isSafe(Eigen::Vector3d(0.5, 0.5, 0.5)));
}

}  // namespace
}  // namespace murmur::planning
