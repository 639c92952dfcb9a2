#include <cmath>

#include <gtest/gtest.h>

#include "world_sim/app/robot_fleet.h"
#include "world_sim/scene/primitives.h"

namespace murmur::world_sim {
namespace {

constexpr double kTickS = 0.1;
constexpr double kWallX = 2.0;

/// Rest-to-rest quintic from a to b over one tick starting at t0_s.
motion::PolyTrajectory oneTick(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t0_s) {
  motion::PolySegment seg;
  seg.duration_s = kTickS;
  for (int axis = 0; axis < 3; ++axis)
    seg.coeffs[static_cast<std::size_t>(axis)] = motion::quinticBoundary(a[axis], 0, 0, b[axis], 0, 0, kTickS);
  return motion::PolyTrajectory(t0_s, {seg});
}

/// A wall (the plane x = kWallX) and two robots 1 m before it, 3 m apart.
struct FleetFixture {
  scene::World world = [] {
    scene::World w;
    scene::TriangleMesh plane = scene::makePlane(Eigen::Vector3d::UnitX(), {20.0, 20.0});
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(kWallX, 0.0, 0.0);
    plane.transform(T);
    w.addGenerated("wall", "test:wall", plane);
    w.updateBounds();
    return w;
  }();
  motion::CollisionChecker checker{world.mesh, {}};
  BodiesSection config = [] {
    BodiesSection c;
    c.start_poses = {{kWallX - 1.0, 0.0, 0.0, 0.0}, {kWallX - 1.0, 3.0, 0.0, 0.0}};
    return c;
  }();
  RobotFleet fleet{checker, config, world, 2};
  std::uint32_t seq = 0;

  /// Commands `robot` a one-tick move by delta from where it is, starting at tick `tick`.
  void push(std::uint16_t robot, const Eigen::Vector3d& delta, int tick) {
    const Eigen::Vector3d p = fleet.body(robot).state().position_W;
    fleet.command(robot, ++seq, oneTick(p, p + delta, tick * kTickS));
  }
};

// world_sim.json's events and counts: one event per contact, however many ticks it lasts.
TEST(RobotFleet, ReportsOneEventPerContactWithItsTicks) {
  FleetFixture f;
  int begun = 0;
  for (int tick = 0; tick < 30; ++tick) {
    f.push(1, {0.2, 0.0, 0.0}, tick);  // pressed into the wall throughout
    if (tick >= 10 && tick < 20) f.push(2, {0.2, 0.0, 0.0}, tick);  // into the wall from tick 10 ...
    if (tick >= 20) f.push(2, {-0.1, 0.0, 0.0}, tick);  // ... then away from it
    begun += static_cast<int>(f.fleet.step({1, 2}, (tick + 1) * kTickS).size());
  }
  EXPECT_EQ(begun, 2);
  EXPECT_EQ(f.fleet.collisions(1), 1);
  EXPECT_EQ(f.fleet.collisions(2), 1);
  EXPECT_EQ(f.fleet.totalCollisions(), 2);
  const std::vector<CollisionEvent> events = f.fleet.collisionEvents();
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].robot, 1);  // robot 1 hit first
  EXPECT_EQ(events[1].robot, 2);
  EXPECT_LT(events[0].contact.start_s, events[1].contact.start_s);
  EXPECT_TRUE(events[0].contact.open);
  EXPECT_EQ(events[0].contact.ticks, 30 - static_cast<int>(std::lround(events[0].contact.start_s / kTickS)) + 1);
  EXPECT_FALSE(events[1].contact.open);
  EXPECT_GT(events[1].contact.ticks, 1);
  for (const CollisionEvent& e : events)
    EXPECT_DOUBLE_EQ(e.contact.nearest_triangle_m, f.checker.clearance(e.contact.position_W, 1.0));
}

}  // namespace
}  // namespace murmur::world_sim
