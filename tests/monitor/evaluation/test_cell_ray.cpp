#include <array>
#include <cstdlib>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "monitor/evaluation/cell_ray.h"

namespace murmur::monitor {
namespace {

constexpr double kResM = 0.1;
constexpr double kAgreeShare = 0.99;  // rays whose cells equal OctoMap's exactly (ties on cell corners may differ)
constexpr int kRays = 2000;
const std::array<long, 3> kDims{40, 30, 20};

std::array<long, 3> coords(std::size_t index) {
  return {static_cast<long>(index) % kDims[0], (static_cast<long>(index) / kDims[0]) % kDims[1],
          static_cast<long>(index) / (kDims[0] * kDims[1])};
}

TEST(TraverseCells, IsAFaceConnectedWalkFromStartToBeforeEnd) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int r = 0; r < kRays; ++r) {
    const Eigen::Vector3d a(u(rng) * kDims[0], u(rng) * kDims[1], u(rng) * kDims[2]);
    const Eigen::Vector3d b(u(rng) * kDims[0], u(rng) * kDims[1], u(rng) * kDims[2]);
    std::vector<std::size_t> cells;
    const std::size_t end = traverseCells(a, b, kDims, [&](std::size_t i) { cells.push_back(i); });
    const auto ca = cellOf(a, kDims);
    const auto cb = cellOf(b, kDims);
    EXPECT_EQ(coords(end), cb);
    const long manhattan = std::labs(ca[0] - cb[0]) + std::labs(ca[1] - cb[1]) + std::labs(ca[2] - cb[2]);
    ASSERT_EQ(static_cast<long>(cells.size()), manhattan);
    if (cells.empty()) continue;
    EXPECT_EQ(coords(cells.front()), ca);
    cells.push_back(end);
    for (std::size_t k = 1; k < cells.size(); ++k) {
      const auto p = coords(cells[k - 1]);
      const auto q = coords(cells[k]);
      ASSERT_EQ(std::labs(p[0] - q[0]) + std::labs(p[1] - q[1]) + std::labs(p[2] - q[2]), 1);
    }
  }
}

TEST(TraverseCells, VisitsTheSameCellsAsOctomapComputeRayKeys) {
  const octomap::OcTree tree(kResM);
  const octomap::OcTreeKey lo = tree.coordToKey(-2.05, -1.55, -0.95);
  const Eigen::Vector3d lo_W(tree.keyToCoord(lo[0]) - 0.5 * kResM, tree.keyToCoord(lo[1]) - 0.5 * kResM,
                             tree.keyToCoord(lo[2]) - 0.5 * kResM);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int agree = 0;
  octomap::KeyRay ray;
  for (int r = 0; r < kRays; ++r) {
    const Eigen::Vector3d a(u(rng) * kDims[0], u(rng) * kDims[1], u(rng) * kDims[2]);
    const Eigen::Vector3d b(u(rng) * kDims[0], u(rng) * kDims[1], u(rng) * kDims[2]);
    std::vector<std::size_t> ours;
    traverseCells(a, b, kDims, [&](std::size_t i) { ours.push_back(i); });
    const Eigen::Vector3d a_W = lo_W + kResM * a;
    const Eigen::Vector3d b_W = lo_W + kResM * b;
    ASSERT_TRUE(tree.computeRayKeys(octomap::point3d(static_cast<float>(a_W.x()), static_cast<float>(a_W.y()),
                                                     static_cast<float>(a_W.z())),
                                    octomap::point3d(static_cast<float>(b_W.x()), static_cast<float>(b_W.y()),
                                                     static_cast<float>(b_W.z())),
                                    ray));
    std::vector<std::size_t> theirs;
    for (const octomap::OcTreeKey& k : ray) {
      theirs.push_back(static_cast<std::size_t>((k[0] - lo[0]) + kDims[0] * ((k[1] - lo[1]) + kDims[1] * (k[2] - lo[2]))));
    }
    agree += ours == theirs ? 1 : 0;
  }
  EXPECT_GE(agree, static_cast<int>(kAgreeShare * kRays)) << agree << " of " << kRays;
}

TEST(TraverseCells, SameCellVisitsNothing) {
  int visits = 0;
  const std::size_t end = traverseCells({3.2, 4.5, 1.1}, {3.8, 4.1, 1.9}, kDims, [&](std::size_t) { ++visits; });
  EXPECT_EQ(visits, 0);
  EXPECT_EQ(coords(end), (std::array<long, 3>{3, 4, 1}));
}

}  // namespace
}  // namespace murmur::monitor
