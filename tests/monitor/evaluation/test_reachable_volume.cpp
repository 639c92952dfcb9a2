// ReachableVolume against the brute-force flood fill (tests/monitor/evaluation/reachable_oracle.h):
// the same cells, exactly, on small worlds where the answer is also known by hand.
#include <cmath>
#include <deque>
#include <random>
#include <stop_token>
#include <vector>

#include <gtest/gtest.h>

#include "monitor/evaluation/reachable_volume.h"
#include "tests/monitor/evaluation/reachable_oracle.h"
#include "tests/support/tunnel_grid_mesh.h"
#include "world_sim/motion/collision_checker.h"

namespace murmur::monitor {
namespace {

using testing::addBox;
using testing::bruteForceReachable;
using testing::latticeOver;

constexpr double kRadiusM = 0.3;     // world_sim's default body radius
constexpr double kWallM = 0.1;       // thickness of the dividing walls
constexpr double kWideDoorM = 1.0;   // > 2 x radius: the body passes
constexpr double kNarrowDoorM = 0.5; // < 2 x radius: it does not
constexpr double kVolumeTolM3 = 1e-9;

/// Compares the fast set with the oracle cell by cell; returns the number of reachable cells.
std::size_t expectSameAsBruteForce(const scene::TriangleMesh& mesh, const CellLattice& lattice, const Eigen::AlignedBox3d& region,
                                   const std::vector<Eigen::Vector3d>& seeds, double radius_m = kRadiusM) {
  const std::optional<ReachableVolume> fast =
      ReachableVolume::compute(mesh, lattice, region, seeds, ReachableVolume::Config{radius_m});
  EXPECT_TRUE(fast.has_value());
  if (!fast) return 0;
  const std::vector<char> oracle = bruteForceReachable(mesh, lattice, region, seeds, radius_m);
  std::size_t expected = 0, mismatches = 0;
  for (std::size_t c = 0; c < lattice.cellCount(); ++c) {
    expected += oracle[c] != 0 ? 1 : 0;
    if ((oracle[c] != 0) != fast->contains(c) && ++mismatches <= 5) {
      const auto [i, j, k] = lattice.cellOf(c);
      ADD_FAILURE() << "cell (" << i << ", " << j << ", " << k << "): oracle " << int(oracle[c]) << ", fast " << fast->contains(c);
    }
  }
  EXPECT_EQ(mismatches, 0U);
  EXPECT_EQ(fast->cellCount(), expected);
  std::size_t listed = 0;
  fast->forEachCell([&](std::size_t c) {
    ++listed;
    EXPECT_NE(oracle[c], 0) << "listed cell " << c;
  });
  EXPECT_EQ(listed, expected);
  EXPECT_NEAR(fast->volume_m3(), static_cast<double>(expected) * lattice.cellVolume_m3(), kVolumeTolM3);
  return expected;
}

/// A closed room lo..hi (its surface only: the world around it is free too).
scene::TriangleMesh room(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  scene::TriangleMesh mesh;
  addBox(mesh, lo, hi);
  return mesh;
}

/// Two rooms x in [0, 3] and [3, 6], y in [0, 3], z in [0, 2] under one shell, split at x = 3 by
/// a wall 0.1 m thick with a door door_m wide (centred in y) and 1.8 m high.
scene::TriangleMesh twoRooms(double door_m) {
  scene::TriangleMesh mesh = room({0.0, 0.0, 0.0}, {6.0, 3.0, 2.0});
  const double x0 = 3.0 - 0.5 * kWallM, x1 = 3.0 + 0.5 * kWallM;
  addBox(mesh, {x0, 0.0, 0.0}, {x1, 1.5 - 0.5 * door_m, 2.0});
  addBox(mesh, {x0, 1.5 + 0.5 * door_m, 0.0}, {x1, 3.0, 2.0});
  addBox(mesh, {x0, 1.5 - 0.5 * door_m, 1.8}, {x1, 1.5 + 0.5 * door_m, 2.0});
  return mesh;
}

/// A lattice a little larger than the two rooms, its origin off the room's corner, dims not
/// multiples of a block.
CellLattice twoRoomsLattice(double res_m) {
  return latticeOver(Eigen::AlignedBox3d(Eigen::Vector3d(-0.23, -0.17, -0.11), Eigen::Vector3d(6.21, 3.26, 2.14)), res_m);
}

const Eigen::Vector3d kSeedA(1.0, 1.2, 1.0);  // in the first room
const Eigen::Vector3d kInB(4.5, 1.5, 1.0);    // the second room's middle

class ReachableVolumeAtResolution : public ::testing::TestWithParam<double> {};

TEST_P(ReachableVolumeAtResolution, ClosedRoomHoldsExactlyTheCellsFartherThanTheRadiusFromItsWalls) {
  const double res = GetParam();
  const Eigen::Vector3d lo(0.0, 0.0, 0.0), hi(3.0, 2.0, 1.6);
  const scene::TriangleMesh mesh = room(lo, hi);
  const CellLattice lattice = latticeOver(Eigen::AlignedBox3d(Eigen::Vector3d(-0.52, -0.47, -0.33), Eigen::Vector3d(3.41, 2.38, 2.07)), res);
  const Eigen::AlignedBox3d everywhere(Eigen::Vector3d::Constant(-100.0), Eigen::Vector3d::Constant(100.0));
  const std::size_t inside = expectSameAsBruteForce(mesh, lattice, everywhere, {{1.5, 1.0, 0.8}});
  // By hand: per axis, the centres strictly between lo + r and hi - r.
  std::size_t by_hand = 1;
  for (int a = 0; a < 3; ++a) {
    long n = 0;
    for (long i = 0; i < lattice.dims[static_cast<std::size_t>(a)]; ++i) {
      const double c = lattice.centre_W(a == 0 ? i : 0, a == 1 ? i : 0, a == 2 ? i : 0)[a];
      n += c > lo[a] + kRadiusM && c < hi[a] - kRadiusM ? 1 : 0;
    }
    by_hand *= static_cast<std::size_t>(n);
  }
  EXPECT_EQ(inside, by_hand);
  // The outside of the room is free as well, but no path leads there from inside.
  const std::size_t outside = expectSameAsBruteForce(mesh, lattice, everywhere, {{-0.45, 1.0, 0.8}});
  EXPECT_GT(outside, 0U);
  const std::optional<ReachableVolume> from_outside =
      ReachableVolume::compute(mesh, lattice, everywhere, std::vector<Eigen::Vector3d>{{-0.45, 1.0, 0.8}}, {});
  ASSERT_TRUE(from_outside);
  EXPECT_FALSE(from_outside->containsCell(lattice.cellContaining({1.5, 1.0, 0.8})[0], lattice.cellContaining({1.5, 1.0, 0.8})[1],
                                          lattice.cellContaining({1.5, 1.0, 0.8})[2]));
}

INSTANTIATE_TEST_SUITE_P(Resolutions, ReachableVolumeAtResolution, ::testing::Values(0.1, 0.07, 0.13));

bool reaches(const ReachableVolume& v, const Eigen::Vector3d& p_W) {
  const auto c = v.lattice().cellContaining(p_W);
  return v.containsCell(c[0], c[1], c[2]);
}

TEST(ReachableVolume, ADoorWiderThanTheBodyJoinsTheSecondRoom) {
  const scene::TriangleMesh mesh = twoRooms(kWideDoorM);
  const CellLattice lattice = twoRoomsLattice(0.1);
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(6.0, 3.0, 2.0));
  expectSameAsBruteForce(mesh, lattice, box, {kSeedA});
  const auto v = ReachableVolume::compute(mesh, lattice, box, std::vector<Eigen::Vector3d>{kSeedA}, {});
  ASSERT_TRUE(v);
  EXPECT_TRUE(reaches(*v, kInB));
  EXPECT_TRUE(reaches(*v, {3.0, 1.5, 1.0}));  // the doorway's middle
}

TEST(ReachableVolume, ADoorNarrowerThanTheBodyKeepsTheSecondRoomOut) {
  const scene::TriangleMesh mesh = twoRooms(kNarrowDoorM);
  const CellLattice lattice = twoRoomsLattice(0.1);
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(6.0, 3.0, 2.0));
  const std::size_t one_room = expectSameAsBruteForce(mesh, lattice, box, {kSeedA});
  const auto v = ReachableVolume::compute(mesh, lattice, box, std::vector<Eigen::Vector3d>{kSeedA}, {});
  ASSERT_TRUE(v);
  EXPECT_FALSE(reaches(*v, kInB));
  for (std::size_t c = 0; c < lattice.cellCount(); ++c) {
    if (!v->contains(c)) continue;
    const auto [i, j, k] = lattice.cellOf(c);
    // Cells reach into the doorway's recess, never through it.
    ASSERT_LT(lattice.centre_W(i, j, k).x(), 3.0 - 0.5 * kWallM) << "a cell in or beyond the dividing wall";
  }
  // A second seed in the other room adds that room, and the two together are the union.
  const std::size_t both = expectSameAsBruteForce(mesh, lattice, box, {kSeedA, kInB});
  EXPECT_GT(both, one_room);
}

TEST(ReachableVolume, TheGeofenceCutsTheVolume) {
  const scene::TriangleMesh mesh = twoRooms(kWideDoorM);
  const CellLattice lattice = twoRoomsLattice(0.1);
  const Eigen::AlignedBox3d fence(Eigen::Vector3d(-1.0, -1.0, 0.0), Eigen::Vector3d(2.0, 4.0, 1.2));
  const std::size_t fenced = expectSameAsBruteForce(mesh, lattice, fence, {kSeedA});
  const auto v = ReachableVolume::compute(mesh, lattice, fence, std::vector<Eigen::Vector3d>{kSeedA}, {});
  ASSERT_TRUE(v);
  EXPECT_FALSE(reaches(*v, kInB));
  v->forEachCell([&](std::size_t c) {
    const auto [i, j, k] = lattice.cellOf(c);
    const Eigen::Vector3d p = lattice.centre_W(i, j, k);
    ASSERT_TRUE(fence.contains(p)) << p.transpose();
  });
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(6.0, 3.0, 2.0));
  EXPECT_LT(fenced, expectSameAsBruteForce(mesh, lattice, box, {kSeedA}));
  // A seed outside the fence, far outside the lattice or not a number starts nothing.
  const auto outside = ReachableVolume::compute(mesh, lattice, fence,
                                                std::vector<Eigen::Vector3d>{kInB, {1e30, 0.0, 1.0}, {std::nan(""), 1.0, 1.0}}, {});
  ASSERT_TRUE(outside);
  EXPECT_EQ(outside->cellCount(), 0U);
  EXPECT_EQ(outside->stats().seeds_rejected, 3U);
}

TEST(ReachableVolume, RandomTrianglesInARoomMatchTheOracle) {
  std::mt19937 rng(20260611);
  std::uniform_real_distribution<double> pos(0.2, 3.8), size(-0.8, 0.8);
  scene::TriangleMesh mesh = room({0.0, 0.0, 0.0}, {4.0, 3.0, 2.0});
  for (int t = 0; t < 40; ++t) {
    const Eigen::Vector3d a(pos(rng), 0.75 * pos(rng), 0.5 * pos(rng));
    const auto ia = mesh.addVertex(a);
    const auto ib = mesh.addVertex(a + Eigen::Vector3d(size(rng), size(rng), size(rng)));
    const auto ic = mesh.addVertex(a + Eigen::Vector3d(size(rng), size(rng), size(rng)));
    mesh.addTriangle(ia, ib, ic);
  }
  const CellLattice lattice = latticeOver(Eigen::AlignedBox3d(Eigen::Vector3d(-0.14, -0.08, -0.02), Eigen::Vector3d(4.11, 3.05, 2.13)), 0.1);
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(4.0, 3.0, 2.0));
  for (const double radius : {0.15, 0.3, 0.45}) {
    SCOPED_TRACE(radius);
    EXPECT_GT(expectSameAsBruteForce(mesh, lattice, box, {{2.0, 1.5, 1.0}, {0.5, 0.5, 0.5}, {3.5, 2.5, 1.5}}, radius), 0U);
  }
}

TEST(ReachableVolume, TunnelGridHoldsTheCellsWorldSimsCollisionCheckerLetsTheBodyReach) {
  // Tunnels 0.5 m (narrower than the body), 2.0 m and 2.5 m wide; rough faceted walls.
  murmur::testing::TunnelGrid g;
  g.size_x_m = 30.0;
  g.size_y_m = 36.0;
  g.spacing_x_m = 10.0;
  g.spacing_y_m = 12.0;
  g.widths_m = {0.5, 2.0, 2.5};
  const scene::TriangleMesh mesh = murmur::testing::tunnelGridMesh(g, 7);
  const Eigen::AlignedBox3d box = mesh.bounds();
  const CellLattice lattice = latticeOver(box, 0.1);
  const Eigen::Vector3d seed(15.0, 18.0, 1.5);  // the middle crossing (2.0 m by 2.0 m tunnels)
  const auto fast = ReachableVolume::compute(mesh, lattice, box, std::vector<Eigen::Vector3d>{seed}, {});
  ASSERT_TRUE(fast);
  // Oracle: a plain BFS whose free test is world_sim's own CollisionChecker at each cell centre.
  const motion::CollisionChecker checker(mesh, motion::CollisionChecker::Config{});
  ASSERT_EQ(checker.config().radius_m, kRadiusM);
  std::vector<char> reached(lattice.cellCount(), 0);
  auto isFree = [&](long i, long j, long k) { return lattice.contains(i, j, k) && checker.isFree(lattice.centre_W(i, j, k)); };
  const auto s = lattice.cellContaining(seed);
  ASSERT_TRUE(isFree(s[0], s[1], s[2]));
  std::deque<std::array<long, 3>> queue{s};
  reached[lattice.index(s[0], s[1], s[2])] = 1;
  std::size_t count = 1;
  while (!queue.empty()) {
    const auto [i, j, k] = queue.front();
    queue.pop_front();
    for (const auto& d : {std::array<long, 3>{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}) {
      const long a = i + d[0], b = j + d[1], c = k + d[2];
      if (!lattice.contains(a, b, c) || reached[lattice.index(a, b, c)] || !isFree(a, b, c)) continue;
      reached[lattice.index(a, b, c)] = 1;
      ++count;
      queue.push_back({a, b, c});
    }
  }
  EXPECT_GT(count, 300000U);  // about 0.4 km of open tunnel, 3.4-4.6 m2 of it free to the body's centre
  EXPECT_EQ(fast->cellCount(), count);
  std::size_t mismatches = 0;
  fast->forEachCell([&](std::size_t c) { mismatches += reached[c] ? 0 : 1; });
  EXPECT_EQ(mismatches, 0U);
  EXPECT_FALSE(reaches(*fast, {5.0, 3.0, 1.5}));   // inside the 0.5 m tunnel at x = 5
  EXPECT_TRUE(reaches(*fast, {15.0, 3.0, 1.5}));   // the 2.0 m tunnel at x = 15
  EXPECT_FALSE(reaches(*fast, {10.0, 3.0, 1.5}));  // rock
}

TEST(ReachableVolume, ASeedTooCloseToAWallStartsFromTheNearestFreeCellNextToIt) {
  const scene::TriangleMesh mesh = room({0.0, 0.0, 0.0}, {3.0, 2.0, 1.6});
  const CellLattice lattice = latticeOver(Eigen::AlignedBox3d(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(3.0, 2.0, 1.6)), 0.1);
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(3.0, 2.0, 1.6));
  // 0.29 m from the wall x = 0: its cell's centre (0.25 m) is within the radius, the +x neighbour's
  // (0.35 m) is not.
  const std::vector<Eigen::Vector3d> seeds{{0.29, 1.0, 0.8}};
  const std::size_t n = expectSameAsBruteForce(mesh, lattice, box, seeds);
  EXPECT_GT(n, 0U);
  const auto v = ReachableVolume::compute(mesh, lattice, box, seeds, {});
  ASSERT_TRUE(v);
  EXPECT_EQ(v->stats().seeds_used, 1U);
  // Deep in a wall's blocked layer (two cells in): no free neighbour, rejected.
  const auto rejected = ReachableVolume::compute(mesh, lattice, box, std::vector<Eigen::Vector3d>{{0.11, 1.0, 0.8}}, {});
  ASSERT_TRUE(rejected);
  EXPECT_EQ(rejected->stats().seeds_rejected, 1U);
  EXPECT_EQ(rejected->cellCount(), 0U);
}

TEST(ReachableVolume, AStopRequestEndsTheComputationWithoutAResult) {
  const scene::TriangleMesh mesh = twoRooms(kWideDoorM);
  std::stop_source stop;
  stop.request_stop();
  EXPECT_FALSE(ReachableVolume::compute(mesh, twoRoomsLattice(0.1), Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(6, 3, 2)),
                                        std::vector<Eigen::Vector3d>{kSeedA}, {}, stop.get_token()));
}

TEST(ReachableVolume, ConfigValidation) {
  config::Issues issues;
  ReachableVolume::Config{0.0}.validate(issues);
  EXPECT_FALSE(issues.empty());
  config::Issues fine;
  ReachableVolume::Config{}.validate(fine);
  EXPECT_TRUE(fine.empty());
}

}  // namespace
}  // namespace murmur::monitor
