#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "robot_agent/planning/information_reward.h"
#include "robot_agent/planning/ray_traversal.h"

namespace murmur::planning {
namespace {

constexpr double kTraversalTol = 1e-9;  // metres, interval bookkeeping
constexpr double kRepeatTol = 1e-9;     // relative: a repeated view adds (almost) nothing

// A 6 m x 6 m x 3 m grid: known free in a 2 m box around (1.5, 3, 1.5), unknown elsewhere,
// with a known occupied wall at x = 5.
GridSnapshot roomGrid() {
  GridSnapshot g = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {60, 60, 30}, 0.5F);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d c = g.cellCenter_W(g.unlinear(i));
    if ((c - Eigen::Vector3d(1.5, 3.0, 1.5)).cwiseAbs().maxCoeff() < 1.0) g.occupancy[static_cast<std::size_t>(i)] = 0.1F;
    if (c.x() > 5.0) g.occupancy[static_cast<std::size_t>(i)] = 0.97F;
  }
  return g;
}

InformationReward::Config smallCamera() {
  InformationReward::Config c;
  c.camera.beam_stride_px = 32;  // 10 x 8 beams
  return c;
}

TEST(RayTraversal, VisitsTheCellsOfDenseSamplesInOrderWithContiguousIntervals) {
  const GridSnapshot g = GridSnapshot::filled({-1.0, -0.5, 0.2}, 0.1, {20, 15, 10}, 0.5F);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d origin(-1.0 + 1.0 + u(rng), 0.25 + 0.7 * u(rng), 0.7 + 0.5 * u(rng));
    const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const double max_range = 1.5 + u(rng);
    std::vector<std::int64_t> cells;
    double t_prev = 0.0, first_t = -1.0;
    traverseRay(g, origin, dir, max_range, [&](std::int64_t idx, double t_in, double t_out) {
      if (first_t < 0.0) first_t = t_in;
      else EXPECT_NEAR(t_in, t_prev, kTraversalTol);
      EXPECT_LE(t_in, t_out);
      // The midpoint of the interval lies in the visited cell.
      EXPECT_EQ(*g.indexOf(origin + dir * (0.5 * (t_in + t_out))), idx);
      t_prev = t_out;
      cells.push_back(idx);
      return true;
    });
    // Every cell hit by dense sampling of the (in-grid part of the) ray is visited.
    const std::set<std::int64_t> visited(cells.begin(), cells.end());
    EXPECT_EQ(visited.size(), cells.size());
    for (double t = 0.0; t <= max_range; t += 1e-3) {
      const auto idx = g.indexOf(origin + dir * t);
      if (idx) {
        EXPECT_TRUE(visited.count(*idx)) << "trial " << trial << " t " << t;
      }
    }
  }
}

TEST(InformationReward, ZeroWhenEverythingIsKnownAndPositiveWithUnknown) {
  InformationReward info(smallCamera());
  GridSnapshot known = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {60, 60, 30}, 0.0F);
  for (std::int64_t i = 0; i < known.size(); ++i)
    if (known.unlinear(i).x() >= 45) known.occupancy[static_cast<std::size_t>(i)] = 1.0F;
  const ViewPose pose{{1.5, 3.0, 1.5}, 0.0};
  EXPECT_NEAR(info.view(known, pose), 0.0, 1e-9);
  const GridSnapshot room = roomGrid();
  EXPECT_GT(info.view(room, pose), 1.0);
}

TEST(InformationReward, CellsAtTheMapClampsCountAsKnown) {
  GridSnapshot g = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {60, 60, 30}, 0.12F);
  for (std::int64_t i = 0; i < g.size(); ++i)
    if (g.unlinear(i).x() >= 45) g.occupancy[static_cast<std::size_t>(i)] = 0.97F;
  const ViewPose pose{{1.5, 3.0, 1.5}, 0.0};
  InformationReward plain(smallCamera());
  EXPECT_GT(plain.view(g, pose), 1.0);  // p = 0.12 cells are uncertain to CSQMI
  InformationReward::Config c = smallCamera();
  c.known_free_below = 0.125;
  c.known_occupied_above = 0.965;
  InformationReward clamped(c);
  EXPECT_NEAR(clamped.view(g, pose), 0.0, 1e-9);
}

TEST(InformationReward, ObservedCellsCountAsKnownAndOnlyUnobservedOnesCarryInformation) {
  // Free space to x = 3 m, then a band of undecided surface-like cells (p 0.45 and 0.55, i.e.
  // observed), then unobserved space (exactly 0.5) behind them.
  const auto grid = [](float near_band, float far_band) {
    GridSnapshot g = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {60, 60, 30}, 0.5F);
    for (std::int64_t i = 0; i < g.size(); ++i) {
      const double x = g.cellCenter_W(g.unlinear(i)).x();
      float& o = g.occupancy[static_cast<std::size_t>(i)];
      if (x < 3.0) o = 0.1F;
      else if (x < 3.2) o = near_band;
      else if (x < 3.4) o = far_band;
    }
    return g;
  };
  InformationReward::Config c = smallCamera();
  c.known_free_below = 0.35;
  c.known_occupied_above = 0.69;
  c.observed_free_below = 0.5;
  InformationReward info(c);
  const ViewPose pose{{1.5, 3.0, 1.5}, 0.0};
  EXPECT_NEAR(info.rewardOccupancy(0.45), 0.0, 0.0);
  EXPECT_NEAR(info.rewardOccupancy(0.55), 1.0, 0.0);
  EXPECT_NEAR(info.rewardOccupancy(0.5), 0.5, 0.0);
  // Behind an observed occupied band: nothing to learn. Behind an observed free band: the
  // unobserved space beyond still counts, as much as with no band at all.
  EXPECT_NEAR(info.view(grid(0.45F, 0.55F), pose), 0.0, 1e-9);
  const double through_free_band = info.view(grid(0.45F, 0.45F), pose);
  EXPECT_GT(through_free_band, 1.0);
  EXPECT_NEAR(through_free_band, info.view(grid(0.1F, 0.1F), pose), 1e-9);
  // Off, the same bands are uncertain themselves and carry information.
  c.observed_free_below = 0.0;
  InformationReward off(c);
  EXPECT_GT(off.view(grid(0.45F, 0.55F), pose), 1.0);
}

TEST(InformationReward, UncertainCellsAreTheOnesItsBeamsReach) {
  // Known free up to x = 3 m, unknown from there, a known wall at x = 5 m.
  GridSnapshot g = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {60, 60, 30}, 0.1F);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const double x = g.cellCenter_W(g.unlinear(i)).x();
    if (x > 3.0) g.occupancy[static_cast<std::size_t>(i)] = 0.5F;
    if (x > 5.0) g.occupancy[static_cast<std::size_t>(i)] = 0.97F;
  }
  InformationReward::Config c = smallCamera();
  c.known_free_below = 0.35;
  c.known_occupied_above = 0.69;
  const InformationReward info(c);
  std::vector<std::int64_t> cells;
  info.uncertainCells(g, {{1.5, 3.0, 1.5}, 0.0}, cells);
  ASSERT_FALSE(cells.empty());
  // Oracle: every listed cell is unknown and in front of the wall; each beam stops within a
  // few unknown cells (reach 0.5^k < 1e-4 after 14 cells), so none is deep behind x = 3 m.
  for (const std::int64_t i : cells) {
    EXPECT_EQ(g.occupancy[static_cast<std::size_t>(i)], 0.5F);
    EXPECT_LT(g.cellCenter_W(g.unlinear(i)).x(), 3.0 + 15 * 0.1 * std::sqrt(3.0));
  }
  // Looking away from the unknown side (yaw pi: towards x = 0, all known): none.
  cells.clear();
  info.uncertainCells(g, {{2.5, 3.0, 1.5}, M_PI}, cells);
  EXPECT_TRUE(cells.empty());
}

TEST(InformationReward, RepeatedViewAddsAlmostNothing) {
  InformationReward info(smallCamera());
  const GridSnapshot room = roomGrid();
  const ViewPose pose{{1.5, 3.0, 1.5}, 0.2};
  const double single = info.view(room, pose);
  std::vector<double> gains;
  const std::vector<ViewPose> twice{pose, pose};
  const double joint = info.sequence(room, twice, &gains);
  ASSERT_EQ(gains.size(), 2U);
  EXPECT_NEAR(gains[0], single, kRepeatTol * single);
  EXPECT_NEAR(joint, single, 1e-3 * single);
  EXPECT_LT(gains[1], 1e-3 * single);
}

TEST(InformationReward, OverlappingViewsAddLessThanTheirSumDisjointViewsAddTheirSum) {
  InformationReward info(smallCamera());
  const GridSnapshot room = roomGrid();
  const ViewPose a{{1.5, 3.0, 1.5}, 0.0};
  const ViewPose b{{1.5, 3.0, 1.5}, 0.5};  // 90 degree fov: overlaps a by 2/3
  const double ra = info.view(room, a), rb = info.view(room, b);
  const std::vector<ViewPose> ab{a, b};
  const double joint = info.sequence(room, ab);
  EXPECT_LT(joint, ra + rb - 0.1 * std::min(ra, rb));
  EXPECT_GE(joint, std::max(ra, rb) - 1e-9 * ra);
  // Views that cross no common cell: the joint reward is exactly the sum.
  const ViewPose c{{1.5, 1.0, 1.5}, -M_PI / 2};
  const ViewPose d{{1.5, 5.0, 1.5}, M_PI / 2};
  const std::vector<ViewPose> cd{c, d};
  EXPECT_NEAR(info.sequence(room, cd), info.view(room, c) + info.view(room, d), 1e-9);
  // Order matters only through the claims: the first view keeps its full value.
  const std::vector<ViewPose> ba{b, a};
  std::vector<double> gains;
  info.sequence(room, ba, &gains);
  EXPECT_NEAR(gains[0], rb, 1e-9 * rb);
}

TEST(InformationReward, SequencesAreIndependentOfEachOther) {
  InformationReward info(smallCamera());
  const GridSnapshot room = roomGrid();
  const ViewPose a{{1.5, 3.0, 1.5}, 0.0};
  const std::vector<ViewPose> aa{a, a};
  const double first = info.sequence(room, aa);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(info.sequence(room, aa), first);
  EXPECT_DOUBLE_EQ(info.view(room, a), info.sequence(room, std::span<const ViewPose>(&a, 1)));
}

TEST(InformationReward, PrefixCacheGivesTheSameRewardsAsRecomputing) {
  InformationReward info(smallCamera());
  const GridSnapshot room = roomGrid();
  ViewPrefixCache cache(64);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  // Sequences sharing prefixes (a small tree of poses), evaluated in a scrambled order.
  std::vector<std::vector<ViewPose>> seqs;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 2; ++c)
        seqs.push_back({{{1.5, 3.0, 1.5}, 0.4 * a}, {{1.6 + 0.1 * b, 3.0, 1.5}, 0.3 * b}, {{1.7, 3.1, 1.5 + 0.1 * c}, u(rng)}});
  std::shuffle(seqs.begin(), seqs.end(), rng);
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& seq : seqs) {
      std::vector<double> g_plain, g_cached;
      const double plain = info.sequence(room, seq, &g_plain);
      const double cached = info.sequence(room, seq, &g_cached, &cache);
      EXPECT_EQ(plain, cached);
      EXPECT_EQ(g_plain, g_cached);
    }
  }
  EXPECT_EQ(cache.size(), 3U + 9U);  // distinct prefixes of length 1 and 2
  ViewPrefixCache tiny(2);
  for (const auto& seq : seqs) EXPECT_EQ(info.sequence(room, seq, nullptr, &tiny), info.sequence(room, seq));
  EXPECT_EQ(tiny.size(), 2U);
}

TEST(CameraModel, BeamsAreUnitAndSpanTheFieldOfView) {
  CameraModel::Config c;
  c.beam_stride_px = 16;
  const CameraModel cam(c);
  EXPECT_EQ(cam.beamCount(), 20 * 15);
  double max_yaw = 0.0;
  for (const Eigen::Vector3d& d : cam.directions_B()) {
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    EXPECT_GT(d.x(), 0.0);
    max_yaw = std::max(max_yaw, std::atan2(std::abs(d.y()), d.x()));
  }
  EXPECT_LT(max_yaw, 0.5 * c.horizontal_fov_rad);
  EXPECT_GT(max_yaw, 0.4 * c.horizontal_fov_rad);
}

}  // namespace
}  // namespace murmur::planning
