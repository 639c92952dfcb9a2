#include <algorithm>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "common/geometry/voxel_traversal.h"

namespace murmur::geometry {
namespace {

struct CollectWalker {
  std::vector<Eigen::Vector3i> cells;
  bool ended = false;
  void operator()(const CellStep<float>& s) {
    cells.emplace_back(s.x, s.y, s.z);
    ended = s.ends_here;
  }
};

struct Less {
  bool operator()(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  }
};

// Length of the segment a -> b inside the cell (closed box), by slab clipping in double.
double lengthInCell(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3i& c, double res) {
  double t0 = 0.0;
  double t1 = 1.0;
  for (int i = 0; i < 3; ++i) {
    const double lo = c[i] * res;
    const double hi = (c[i] + 1) * res;
    const double d = static_cast<double>(b[i]) - a[i];
    if (d == 0.0) {
      if (a[i] < lo || a[i] > hi) return 0.0;
      continue;
    }
    double ta = (lo - a[i]) / d;
    double tb = (hi - a[i]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0 ? (t1 - t0) * (b - a).cast<double>().norm() : 0.0;
}

// Oracle: the cells hit by points sampled every `step` along the clipped segment.
// Measure-zero boundary cases: AW may also visit cells the segment crosses over a length
// shorter than the sampling step (or only touches at an edge); those are checked by length.
TEST(VoxelTraversal, MatchesDenseSamplingOnRandomSegments) {
  constexpr float kRes = 0.1F;
  constexpr double kSampleStep = 1e-4;         // metres between oracle samples
  constexpr double kShortCrossingM = 2 * kSampleStep;  // AW-only cells must be crossed shorter than this
  const CellBox box{Eigen::Vector3i(-20, -15, -10), Eigen::Vector3i(20, 15, 10)};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-3.0F, 3.0F);
  int extra = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::Vector3f a(u(rng), u(rng), u(rng));
    const Eigen::Vector3f b(u(rng), u(rng), u(rng));
    CollectWalker w;
    const bool hit = traverseSegment(a, b, kRes, box, w);
    std::set<Eigen::Vector3i, Less> oracle;
    const double len = (b - a).cast<double>().norm();
    const int n = static_cast<int>(len / kSampleStep) + 1;
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector3d p = a.cast<double>() + (b - a).cast<double>() * (static_cast<double>(k) / n);
      const Eigen::Vector3i c((p / kRes).array().floor().cast<int>());
      if (box.contains(c)) oracle.insert(c);
    }
    ASSERT_EQ(hit, !oracle.empty() || !w.cells.empty()) << trial;
    const std::set<Eigen::Vector3i, Less> walked(w.cells.begin(), w.cells.end());
    ASSERT_EQ(walked.size(), w.cells.size()) << "a cell visited twice, trial " << trial;
    for (const auto& c : oracle) ASSERT_TRUE(walked.count(c)) << "missed cell, trial " << trial;
    for (std::size_t k = 1; k < w.cells.size(); ++k) {
      ASSERT_EQ((w.cells[k] - w.cells[k - 1]).cwiseAbs().sum(), 1) << "cells not face-adjacent";
    }
    for (const auto& c : walked) {
      if (oracle.count(c) == 0) {
        ++extra;
        EXPECT_LT(lengthInCell(a, b, c, kRes), kShortCrossingM) << "trial " << trial;
      }
    }
    const Eigen::Vector3i end_cell((b / kRes).array().floor().cast<int>());
    if (hit) {
      EXPECT_EQ(w.ended, box.contains(end_cell));
    }
    if (w.ended) {
      EXPECT_EQ(w.cells.back(), end_cell);
    }
  }
  EXPECT_LT(extra, 20);
}

TEST(VoxelTraversal, AxisAlignedAndDegenerateSegments) {
  const CellBox box{Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(10, 10, 10)};
  CollectWalker w;
  ASSERT_TRUE(traverseSegment(Eigen::Vector3f(0.05F, 0.05F, 0.05F), Eigen::Vector3f(0.55F, 0.05F, 0.05F), 0.1F, box, w));
  ASSERT_EQ(w.cells.size(), 6U);
  EXPECT_EQ(w.cells.back(), Eigen::Vector3i(5, 0, 0));
  EXPECT_TRUE(w.ended);

  CollectWalker same;
  ASSERT_TRUE(traverseSegment(Eigen::Vector3f(0.33F, 0.33F, 0.33F), Eigen::Vector3f(0.33F, 0.33F, 0.33F), 0.1F, box, same));
  EXPECT_EQ(same.cells.size(), 1U);
  EXPECT_TRUE(same.ended);

  CollectWalker outside;
  EXPECT_FALSE(traverseSegment(Eigen::Vector3f(-1, -1, -1), Eigen::Vector3f(-0.5F, 2, 2), 0.1F, box, outside));
  EXPECT_TRUE(outside.cells.empty());

  // Enters and leaves: clipped to the box, the endpoint outside is not an end cell.
  CollectWalker through;
  ASSERT_TRUE(traverseSegment(Eigen::Vector3f(-1, 0.55F, 0.55F), Eigen::Vector3f(2, 0.55F, 0.55F), 0.1F, box, through));
  EXPECT_EQ(through.cells.size(), 10U);
  EXPECT_EQ(through.cells.front(), Eigen::Vector3i(0, 5, 5));
  EXPECT_FALSE(through.ended);
}


// Slab entry and exit parameters of the segment a -> b with the closed cell c (t0 > t1: missed).
std::pair<double, double> slab(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3i& c, double res) {
  double t0 = 0.0;
  double t1 = 1.0;
  for (int i = 0; i < 3; ++i) {
    const double d = b[i] - a[i];
    if (d == 0.0) continue;
    double ta = (c[i] * res - a[i]) / d;
    double tb = ((c[i] + 1) * res - a[i]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return {t0, t1};
}

TEST(VoxelTraversal, EachStepsTimesAreItsCellsSlabAndChain) {
  constexpr double kRes = 0.1;
  constexpr double kTimeTol = 1e-12;
  const CellBox box{Eigen::Vector3i(-30, -30, -30), Eigen::Vector3i(30, 30, 30)};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng));
    const Eigen::Vector3d b(u(rng), u(rng), u(rng));
    std::vector<CellStep<double>> steps;
    ASSERT_TRUE(traverseSegment(a, b, kRes, box, [&](const CellStep<double>& s) { steps.push_back(s); }));
    ASSERT_FALSE(steps.empty());
    EXPECT_EQ(steps.front().t_in, 0.0);
    EXPECT_EQ(steps.back().t_out, 1.0);
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const CellStep<double>& s = steps[k];
      EXPECT_EQ(s.last, k + 1 == steps.size());
      if (k > 0) EXPECT_EQ(s.t_in, steps[k - 1].t_out);
      const auto [t0, t1] = slab(a, b, Eigen::Vector3i(s.x, s.y, s.z), kRes);
      EXPECT_NEAR(s.t_in, t0, kTimeTol) << "trial " << trial << " step " << k;
      EXPECT_NEAR(s.t_out, t1, kTimeTol) << "trial " << trial << " step " << k;
    }
    EXPECT_TRUE(steps.back().ends_here);
  }
}

TEST(VoxelTraversal, AVisitReturningFalseStopsTheWalk) {
  const CellBox box{Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(10, 10, 10)};
  int visits = 0;
  EXPECT_TRUE(traverseSegment(Eigen::Vector3d(0.05, 0.05, 0.05), Eigen::Vector3d(0.95, 0.05, 0.05), 0.1, box,
                              [&](const CellStep<double>&) { return ++visits < 3; }));
  EXPECT_EQ(visits, 3);
}

TEST(VoxelTraversal, StorageIndexIsTheCircularBuffersForEveryCell) {
  const Eigen::Vector3i size(7, 5, 6);
  const CellBox box{Eigen::Vector3i(-13, 4, -2), Eigen::Vector3i(-6, 9, 4)};  // one buffer's worth, anywhere
  const auto mod = [](int a, int n) { return ((a % n) + n) % n; };
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-0.6F, 0.6F);
  const Eigen::Vector3f centre(-0.95F, 0.65F, 0.1F);
  int cells = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3f a = centre + Eigen::Vector3f(u(rng), u(rng), u(rng));
    const Eigen::Vector3f b = centre + Eigen::Vector3f(u(rng), u(rng), u(rng));
    traverseSegment(a, b, 0.1F, box, size, [&](const CellStep<float>& s) {
      const std::size_t expected = static_cast<std::size_t>(mod(s.x, size.x()) + size.x() * (mod(s.y, size.y()) +
                                                                                         size.y() * mod(s.z, size.z())));
      EXPECT_EQ(s.index, expected);
      EXPECT_TRUE(box.contains(Eigen::Vector3i(s.x, s.y, s.z)));
      ++cells;
    });
  }
  EXPECT_GT(cells, 500);  // most segments cross the box
}

}  // namespace
}  // namespace murmur::geometry
