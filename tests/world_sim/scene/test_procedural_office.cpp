#include <gtest/gtest.h>

#include "tests/world_sim/scene/world_oracles.h"
#include "world_sim/motion/start_pose_sampler.h"
#include "world_sim/render/depth_renderer.h"
#include "world_sim/scene/procedural_office.h"

namespace murmur::scene {
namespace {

constexpr double kRobotRadiusM = 0.3;
constexpr double kFloodCellM = 0.2;
constexpr double kMeasureTolM = 1e-3;  // float vertices, Embree hit distances
constexpr double kFarM = 100.0;

TEST(ProceduralOffice, DefaultConfigIsValid) {
  murmur::config::Issues issues;
  ProceduralOffice::Config().validate(issues);
  EXPECT_TRUE(issues.empty()) << issues.all().front().key << " " << issues.all().front().reason;
}

TEST(ProceduralOffice, BadValuesNameTheirKeys) {
  ProceduralOffice::Config c;
  c.door_width_min_m = 1.5;
  c.size_m = {40.0, 12.0};
  murmur::config::Issues issues;
  c.validate(issues);
  std::vector<std::string> keys;
  for (const auto& issue : issues.all()) keys.push_back(issue.key);
  EXPECT_NE(std::find(keys.begin(), keys.end(), "door_width_min_m"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "size_m"), keys.end());
}

TEST(ProceduralOffice, SameSeedGivesIdenticalTrianglesAndOtherSeedsDiffer) {
  const World a = ProceduralOffice().generate();
  EXPECT_TRUE(testing::sameTriangles(a.mesh, ProceduralOffice().generate().mesh));
  ProceduralOffice::Config c;
  c.seed = 2;
  EXPECT_FALSE(testing::sameTriangles(a.mesh, ProceduralOffice(c).generate().mesh));
}

TEST(ProceduralOffice, DefaultFloorHasTheRequiredRoomsDoorsAndCorridors) {
  const ProceduralOffice office;
  const OfficePlan plan = office.plan();
  const World world = office.generate();
  EXPECT_GE(plan.rooms.size(), 20U);
  EXPECT_NEAR(world.bounds_W.sizes().x(), 40.0, kMeasureTolM);
  EXPECT_NEAR(world.bounds_W.sizes().y(), 30.0, kMeasureTolM);
  for (const OfficeRoom& room : plan.rooms) EXPECT_FALSE(room.doors.empty());
  for (const OfficeDoor& door : plan.doors) {
    EXPECT_GE(door.width_m, 0.9);
    EXPECT_LE(door.width_m, 1.2);
    EXPECT_GE(door.height_m, 2.0);
    EXPECT_LE(door.height_m, 2.1);
  }
  ASSERT_GE(plan.corridors_W.size(), 3U);
  for (const Eigen::AlignedBox2d& corridor : plan.corridors_W) {
    EXPECT_GE(corridor.sizes().minCoeff(), 1.5);
    EXPECT_LE(corridor.sizes().minCoeff(), 2.5);
  }
}

// The openings measured on the triangles: jamb to jamb, floor to lintel, the wall's thickness.
TEST(ProceduralOffice, DoorsMeasuredOnTheMeshMatchThePlan) {
  const ProceduralOffice office;
  const OfficePlan plan = office.plan();
  const World world = office.generate();
  const render::DepthRenderer rays(world.mesh, {});
  for (const OfficeDoor& door : plan.doors) {
    const int along = 1 - door.cross_axis;
    Eigen::Vector3d axis = Eigen::Vector3d::Zero(), cross = Eigen::Vector3d::Zero();
    axis[along] = 1.0;
    cross[door.cross_axis] = 1.0;
    const Eigen::Vector3d centre(door.centre_W.x(), door.centre_W.y(), 1.0);
    const auto left = rays.castRay(centre, axis, kFarM), right = rays.castRay(centre, -axis, kFarM);
    ASSERT_TRUE(left && right);
    EXPECT_NEAR(*left + *right, door.width_m, kMeasureTolM);
    const auto up = rays.castRay(centre, Eigen::Vector3d::UnitZ(), kFarM);
    ASSERT_TRUE(up);
    EXPECT_NEAR(1.0 + *up, door.height_m, kMeasureTolM);
    // From inside the jamb, the wall's faces are half a thickness away on each side.
    const Eigen::Vector3d in_jamb = centre + (0.5 * door.width_m + 0.03) * axis;
    const auto a = rays.castRay(in_jamb, cross, kFarM), b = rays.castRay(in_jamb, -cross, kFarM);
    ASSERT_TRUE(a && b);
    EXPECT_GE(*a + *b, 0.1);
    EXPECT_LE(*a + *b, 0.15);
  }
}

TEST(ProceduralOffice, FloorAndCeilingCloseTheBuilding) {
  const World world = ProceduralOffice().generate();
  const render::DepthRenderer rays(world.mesh, {});
  ASSERT_TRUE(world.start_region_W.has_value());
  const Eigen::Vector3d hall(world.start_region_W->center().x(), world.start_region_W->center().y(), 1.0);
  const auto up = rays.castRay(hall, Eigen::Vector3d::UnitZ(), kFarM);
  const auto down = rays.castRay(hall, -Eigen::Vector3d::UnitZ(), kFarM);
  ASSERT_TRUE(up && down);
  EXPECT_NEAR(*down, 1.0, kMeasureTolM);
  EXPECT_GE(1.0 + *up, 2.5);
  EXPECT_LE(1.0 + *up, 3.0);
  // Every direction from anywhere the robot can reach ends on a surface.
  motion::CollisionChecker::Config cc;
  cc.radius_m = kRobotRadiusM;
  const motion::CollisionChecker checker(world.mesh, cc);
  const testing::FreeSpaceFlood flood(checker, world.bounds_W, kFloodCellM, hall);
  geometry::SplitMix64 rng(11);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d& p = flood.reached()[rng.below(flood.reached().size())];
    EXPECT_TRUE(rays.castRay(p, testing::randomDirection(rng, false), kFarM)) << p.transpose();
  }
}

TEST(ProceduralOffice, EveryRoomIsReachableFromTheHallThroughItsDoor) {
  for (std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    ProceduralOffice::Config c;
    c.seed = seed;
    const ProceduralOffice office(c);
    const OfficePlan plan = office.plan();
    const World world = office.generate();
    motion::CollisionChecker::Config cc;
    cc.radius_m = kRobotRadiusM;
    const motion::CollisionChecker checker(world.mesh, cc);
    const Eigen::Vector3d hall(world.start_region_W->center().x(), world.start_region_W->center().y(), 1.0);
    const testing::FreeSpaceFlood flood(checker, world.bounds_W, kFloodCellM, hall);
    std::vector<int> reached(plan.rooms.size(), 0);
    for (const Eigen::Vector3d& p : flood.reached()) {
      for (std::size_t r = 0; r < plan.rooms.size(); ++r) reached[r] += plan.rooms[r].clear_W.contains(p.head<2>()) ? 1 : 0;
    }
    for (std::size_t r = 0; r < plan.rooms.size(); ++r) {
      // At least a square metre of the room at one height, not just a foot inside the door.
      EXPECT_GE(reached[r] * kFloodCellM * kFloodCellM, 1.0) << "seed " << seed << " room " << r;
    }
  }
}

TEST(ProceduralOffice, FurnitureStandsInsideTheRooms) {
  const ProceduralOffice office;
  const OfficePlan plan = office.plan();
  const World world = office.generate();
  int furnished = 0;
  for (const ModelPlacement& m : world.models) {
    if (m.source != "procedural:furniture" || m.name == "hall_furniture") continue;
    ++furnished;
    const OfficeRoom& room = plan.rooms[std::stoul(m.name.substr(m.name.find('_') + 1))];
    Eigen::AlignedBox3d box;
    for (std::size_t t = m.first_triangle; t < m.first_triangle + m.triangle_count; ++t) {
      for (int k = 0; k < 3; ++k) box.extend(world.mesh.corner(t, k));
    }
    const Eigen::AlignedBox2d room_grown(room.clear_W.min().array() - kMeasureTolM, room.clear_W.max().array() + kMeasureTolM);
    EXPECT_TRUE(room_grown.contains(Eigen::AlignedBox2d(box.min().head<2>(), box.max().head<2>()))) << m.name;
    EXPECT_LT(box.max().z(), 2.1) << m.name;
  }
  EXPECT_GE(furnished, static_cast<int>(plan.rooms.size()) * 3 / 4);
}

TEST(ProceduralOffice, StartsAreSampledFreeInTheHall) {
  const World world = ProceduralOffice().generate();
  motion::CollisionChecker::Config cc;
  cc.radius_m = kRobotRadiusM;
  const motion::CollisionChecker checker(world.mesh, cc);
  const motion::StartPoseSampler::Config sc;
  const auto starts = motion::StartPoseSampler::sampleInWorld(checker, world, 3, 7, sc);
  ASSERT_EQ(starts.size(), 3U);
  for (const Eigen::Vector3d& p : starts) {
    EXPECT_TRUE(world.start_region_W->contains(p)) << p.transpose();
    EXPECT_GT(checker.clearance(p, 1.0), kRobotRadiusM + sc.clearance_margin_m) << p.transpose();
    EXPECT_NEAR(p.z(), sc.height_above_floor_m, 1e-12);
  }
}

}  // namespace
}  // namespace murmur::scene
