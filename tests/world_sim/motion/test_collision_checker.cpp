#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "world_sim/motion/collision_checker.h"
#include "world_sim/scene/primitives.h"
#include "world_sim/scene/procedural_warehouse.h"

namespace murmur::motion {
namespace {

constexpr double kDistTolM = 1e-6;

/// Oracle: distance to the nearest triangle, by brute force over all triangles.
double bruteForceDistance(const scene::TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    best = std::min(best, (closestPointOnTriangle(p, mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2)) - p).norm());
  }
  return best;
}

TEST(ClosestPointOnTriangle, MatchesDenseSamplingOfTheTriangle) {
  const Eigen::Vector3d a(0, 0, 0), b(2, 0, 0.5), c(0.3, 1.5, -0.2);
  std::uint64_t s = 3;
  for (int trial = 0; trial < 50; ++trial) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const Eigen::Vector3d p(static_cast<double>(s >> 40) / (1 << 24) * 6 - 3, static_cast<double>((s >> 16) & 0xffffff) / (1 << 24) * 6 - 3,
                            static_cast<double>(trial % 7) - 3.0);
    double sampled = std::numeric_limits<double>::infinity();
    constexpr int kN = 300;
    for (int i = 0; i <= kN; ++i) {
      for (int j = 0; i + j <= kN; ++j) {
        const Eigen::Vector3d q = a + (b - a) * (double(i) / kN) + (c - a) * (double(j) / kN);
        sampled = std::min(sampled, (q - p).norm());
      }
    }
    const double exact = (closestPointOnTriangle(p, a, b, c) - p).norm();
    EXPECT_LE(exact, sampled + 1e-12);
    EXPECT_NEAR(exact, sampled, 0.02);  // sampling grid spacing bound
  }
}

TEST(CollisionChecker, GridClearanceMatchesBruteForce) {
  scene::ProceduralWarehouse::Config wc;
  wc.size_m = {20.0, 16.0, 5.0};
  wc.shelf_height_m = 3.0;
  wc.office_height_m = 2.5;
  const scene::World world = scene::ProceduralWarehouse(wc).generate();
  CollisionChecker::Config cc;
  const CollisionChecker checker(world.mesh, cc);
  std::uint64_t s = 11;
  for (int trial = 0; trial < 200; ++trial) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const Eigen::Vector3d u(static_cast<double>((s >> 11) & 0xfffff) / 0xfffff, static_cast<double>((s >> 31) & 0xfffff) / 0xfffff,
                            static_cast<double>((s >> 51) & 0x1fff) / 0x1fff);
    const Eigen::Vector3d p = world.bounds_W.min() + u.cwiseProduct(world.bounds_W.sizes());
    const double oracle = bruteForceDistance(world.mesh, p);
    const double grid = checker.clearance(p, 1.0);
    if (oracle <= 1.0) {
      EXPECT_NEAR(grid, oracle, kDistTolM) << p.transpose();
    } else {
      EXPECT_GT(grid, 1.0 - kDistTolM);
    }
    EXPECT_EQ(checker.isFree(p), oracle > cc.radius_m) << p.transpose();
  }
}

TEST(CollisionChecker, SweepThroughAThinWallStopsBeforeIt) {
  // A zero-thickness wall at x = 2: a long step straight through it must still be caught.
  const scene::TriangleMesh wall = [] {
    scene::TriangleMesh m = scene::makePlane(Eigen::Vector3d::UnitX(), {10.0, 10.0});
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(2.0, 0.0, 0.0);
    m.transform(T);
    return m;
  }();
  CollisionChecker::Config cc;
  cc.radius_m = 0.3;
  const CollisionChecker checker(wall, cc);
  const auto r = checker.sweep({0.0, 0.0, 0.0}, {5.0, 0.0, 0.0});
  EXPECT_TRUE(r.collided);
  EXPECT_LT(r.last_free_W.x(), 2.0 - cc.radius_m);
  EXPECT_GE(r.last_free_W.x(), 2.0 - cc.radius_m - CollisionChecker::kStopResolutionM);  // against the wall, not a sample short
  EXPECT_NEAR(r.free_fraction, r.last_free_W.x() / 5.0, 1e-12);
  EXPECT_FALSE(checker.sweep({0.0, 0.0, 0.0}, {1.5, 3.0, 0.0}).collided);
}

// Stops at random angles onto the wall: the sphere rests free, within the stop resolution of it.
TEST(CollisionChecker, AStoppedSphereRestsAgainstTheWall) {
  scene::TriangleMesh wall = scene::makePlane(Eigen::Vector3d::UnitX(), {10.0, 10.0});
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(2.0, 0.0, 0.0);
  wall.transform(T);
  const CollisionChecker checker(wall, CollisionChecker::Config{});
  std::uint64_t s = 5;
  for (int trial = 0; trial < 100; ++trial) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const double y = static_cast<double>((s >> 20) & 0xfff) / 0xfff * 4.0 - 2.0, z = static_cast<double>((s >> 40) & 0xfff) / 0xfff * 4.0 - 2.0;
    const Eigen::Vector3d a(0.5, 0.0, 0.0), b(2.0 + static_cast<double>(trial % 5) * 0.3, y, z);
    const CollisionChecker::SweepResult r = checker.sweep(a, b);
    ASSERT_TRUE(r.collided) << b.transpose();
    EXPECT_TRUE(checker.isFree(r.last_free_W)) << b.transpose();
    EXPECT_LE(checker.clearance(r.last_free_W, 1.0), checker.config().radius_m + CollisionChecker::kStopResolutionM) << b.transpose();
    EXPECT_NEAR((r.last_free_W - a).norm(), r.free_fraction * (b - a).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace murmur::motion
