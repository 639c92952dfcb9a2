#include <cstring>

#include <gtest/gtest.h>

#include "world_sim/motion/collision_checker.h"
#include "world_sim/scene/procedural_warehouse.h"

namespace murmur::scene {
namespace {

constexpr double kRobotRadiusM = 0.35;
constexpr double kBoundsTolM = 1e-4;
constexpr double kAisleSampleM = 0.1;

bool sameBytes(const TriangleMesh& a, const TriangleMesh& b) {
  return a.vertices.size() == b.vertices.size() && a.indices == b.indices &&
         std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(float)) == 0;
}

TEST(ProceduralWarehouse, DefaultConfigIsValid) {
  murmur::config::Issues issues;
  ProceduralWarehouse::Config().validate(issues);
  EXPECT_TRUE(issues.empty());
}

TEST(ProceduralWarehouse, SameSeedGivesByteIdenticalTriangles) {
  const World a = ProceduralWarehouse().generate();
  const World b = ProceduralWarehouse().generate();
  EXPECT_TRUE(sameBytes(a.mesh, b.mesh));
  EXPECT_EQ(a.models.size(), b.models.size());
}

TEST(ProceduralWarehouse, DifferentSeedsDiffer) {
  ProceduralWarehouse::Config c;
  c.seed = 2;
  EXPECT_FALSE(sameBytes(ProceduralWarehouse().generate().mesh, ProceduralWarehouse(c).generate().mesh));
}

TEST(ProceduralWarehouse, LargestSizeHasExpectedBoundsAndParts) {
  ProceduralWarehouse::Config c;
  c.size_m = {100.0, 60.0, 12.0};
  c.roof = true;
  murmur::config::Issues issues;
  c.validate(issues);
  ASSERT_TRUE(issues.empty());
  const World w = ProceduralWarehouse(c).generate();
  EXPECT_NEAR(w.bounds_W.min().x(), -50.0, kBoundsTolM);
  EXPECT_NEAR(w.bounds_W.max().y(), 30.0, kBoundsTolM);
  EXPECT_NEAR(w.bounds_W.max().z(), 12.0, kBoundsTolM);
  EXPECT_NEAR(w.bounds_W.min().z(), -0.1, kBoundsTolM);
  int shelves = 0, pillars = 0, clutter = 0, offices = 0, mezzanine = 0, roof = 0;
  for (const ModelPlacement& m : w.models) {
    shelves += m.source == "procedural:shelf";
    pillars += m.source == "procedural:pillar";
    clutter += m.source == "procedural:clutter";
    offices += m.source == "procedural:office";
    mezzanine += m.source == "procedural:mezzanine";
    roof += m.source == "procedural:roof";
  }
  EXPECT_GT(shelves, 20);
  EXPECT_GT(pillars, 10);
  EXPECT_EQ(clutter, c.clutter_count);
  EXPECT_GT(offices, 3);
  EXPECT_EQ(mezzanine, 1);
  EXPECT_EQ(roof, 1);
}

TEST(ProceduralWarehouse, AislesAreFreeForTheRobotSphere) {
  for (std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    ProceduralWarehouse::Config c;
    c.seed = seed;
    const ProceduralWarehouse generator(c);
    const World w = generator.generate();
    const std::vector<Aisle> aisles = generator.aisles();
    ASSERT_GE(aisles.size(), 3U);
    motion::CollisionChecker::Config cc;
    cc.radius_m = kRobotRadiusM;
    const motion::CollisionChecker checker(w.mesh, cc);
    for (const Aisle& a : aisles) {
      EXPECT_GT(a.clear_width_m, 2.0 * kRobotRadiusM);
      const double length = (a.end_W - a.start_W).norm();
      for (double s = 0.0; s <= length; s += kAisleSampleM) {
        for (double z : {kRobotRadiusM + 0.05, 1.5, c.shelf_height_m}) {
          const Eigen::Vector3d p = a.start_W + (a.end_W - a.start_W) * (s / length) + Eigen::Vector3d(0, 0, z);
          ASSERT_TRUE(checker.isFree(p)) << "seed " << seed << " at " << p.transpose();
        }
      }
    }
  }
}

}  // namespace
}  // namespace murmur::scene
