#include <cmath>

#include <gtest/gtest.h>

#include "world_sim/motion/robot_body.h"
#include "world_sim/motion/start_pose_sampler.h"
#include "world_sim/scene/primitives.h"
#include "world_sim/scene/procedural_warehouse.h"

namespace murmur::motion {
namespace {

constexpr double kTickS = 0.1;
constexpr double kJointTolM = 1e-9;     // position jump allowed at a joint
constexpr double kJointSpeedMps = 2.0;  // bounds the test trajectory's speed near the joints
constexpr double kWallX = 2.0;          // the plane of WallFixture

scene::ProceduralWarehouse::Config smallWarehouse() {
  scene::ProceduralWarehouse::Config c;
  c.size_m = {30.0, 20.0, 6.0};
  c.seed = 5;
  return c;
}

/// Straight-line quintic rest-to-rest trajectory from a to b over duration_s, starting at t0.
PolyTrajectory line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t0, double duration_s) {
  PolySegment seg;
  seg.duration_s = duration_s;
  for (int axis = 0; axis < 3; ++axis) {
    seg.coeffs[static_cast<std::size_t>(axis)] = quinticBoundary(a[axis], 0, 0, b[axis], 0, 0, duration_s);
  }
  return PolyTrajectory(t0, {seg});
}

struct Fixture {
  scene::ProceduralWarehouse generator{smallWarehouse()};
  scene::World world = generator.generate();
  CollisionChecker checker{world.mesh, CollisionChecker::Config{}};
};

/// One wall, the plane x = kWallX (20 x 20 m), and a body of radius 0.3 m starting 1 m before it.
struct WallFixture {
  static scene::TriangleMesh wall() {
    scene::TriangleMesh m = scene::makePlane(Eigen::Vector3d::UnitX(), {20.0, 20.0});
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(kWallX, 0.0, 0.0);
    m.transform(T);
    return m;
  }
  CollisionChecker checker{wall(), CollisionChecker::Config{}};
  RobotBody body{checker, {kWallX - 1.0, 0.0, 0.0}, 0.0};
  int tick = 0;
  int stops = 0;

  /// Commands a one-tick move to `to` and steps; counts the steps the world stopped.
  void moveTo(const Eigen::Vector3d& to) {
    body.setTrajectory(line(body.state().position_W, to, tick * kTickS, kTickS));
    ++tick;
    stops += body.step(tick * kTickS) == RobotBody::StepStatus::kCollided ? 1 : 0;
  }
  /// Commands a one-tick move by `delta`.
  void moveBy(const Eigen::Vector3d& delta) { moveTo(body.state().position_W + delta); }
  /// Distance from the body's centre to the wall minus its radius.
  double gapM() const { return kWallX - body.state().position_W.x() - checker.config().radius_m; }
};

TEST(RobotBody, HoversWithoutTrajectory) {
  Fixture f;
  const scene::Aisle aisle = f.generator.aisles().front();
  const Eigen::Vector3d start = aisle.start_W + Eigen::Vector3d(1.0, 0.0, 1.0);
  RobotBody robot(f.checker, start, 0.3);
  for (int k = 1; k <= 10; ++k) EXPECT_EQ(robot.step(k * kTickS), RobotBody::StepStatus::kHovering);
  EXPECT_EQ(robot.state().position_W, start);
  EXPECT_EQ(robot.state().yaw_rad, 0.3);
}

TEST(RobotBody, TrajectoryIntoAWallIsStoppedBeforeTheWallAndCounted) {
  Fixture f;
  const scene::Aisle aisle = f.generator.aisles().front();
  // Fly along the aisle towards -x, through the perimeter aisle and into the end wall.
  const Eigen::Vector3d start = aisle.start_W + Eigen::Vector3d(2.0, 0.0, 1.5);
  const double wall_inner_x = -0.5 * smallWarehouse().size_m.x() + smallWarehouse().wall_thickness_m;
  const Eigen::Vector3d beyond(wall_inner_x - 3.0, start.y(), start.z());
  RobotBody robot(f.checker, start, 0.0);
  robot.setTrajectory(line(start, beyond, 0.0, 4.0));
  int collided_ticks = 0;
  for (int k = 1; k <= 60; ++k) {
    if (robot.step(k * kTickS) == RobotBody::StepStatus::kCollided) ++collided_ticks;
    EXPECT_TRUE(f.checker.isFree(robot.state().position_W));
    EXPECT_GT(robot.state().position_W.x(), wall_inner_x + f.checker.config().radius_m);
  }
  EXPECT_EQ(collided_ticks, 1);
  EXPECT_EQ(robot.state().collisions, 1);
  EXPECT_FALSE(robot.hasTrajectory());
  EXPECT_LT(robot.state().position_W.x(), wall_inner_x + 1.0);  // got close before stopping
}

// A robot pressed into a wall again and again (each command stopped, as a replanning robot's
// would be) is in one contact the whole time.
TEST(RobotBody, CommandedIntoAWallForManyTicksIsOneContact) {
  WallFixture f;
  for (int k = 0; k < 60; ++k) f.moveBy({0.2, 0.0, 0.0});
  EXPECT_GT(f.stops, 50);
  EXPECT_EQ(f.body.state().collisions, 1);
  EXPECT_TRUE(f.body.state().in_contact);
  ASSERT_EQ(f.body.contacts().size(), 1U);
  const Contact& c = f.body.contacts().front();
  EXPECT_TRUE(c.open);
  EXPECT_EQ(c.ticks, f.stops);  // from the first stop on, every push was stopped
  EXPECT_GT(f.gapM(), 0.0);
  EXPECT_LE(f.gapM(), CollisionChecker::kStopResolutionM);  // resting against the wall
}

TEST(RobotBody, LeavingAndHittingAgainIsTwoContacts) {
  WallFixture f;
  for (int k = 0; k < 10; ++k) f.moveBy({0.2, 0.0, 0.0});
  ASSERT_EQ(f.body.state().collisions, 1);
  const int first_stop_tick = f.tick - f.stops + 1;
  // Backing off 1 cm stays within the release margin: the same contact.
  f.moveBy({-0.01, 0.0, 0.0});
  f.moveBy({0.2, 0.0, 0.0});
  EXPECT_EQ(f.body.state().collisions, 1);
  // Backing off 0.5 m ends it (after the step that found the body clear) ...
  f.moveBy({-0.5, 0.0, 0.0});
  EXPECT_FALSE(f.body.state().in_contact);
  ASSERT_EQ(f.body.contacts().size(), 1U);
  EXPECT_FALSE(f.body.contacts().front().open);
  EXPECT_EQ(f.body.contacts().front().ticks, f.tick - first_stop_tick);
  for (int k = 0; k < 5; ++k) f.moveBy({0.0, 0.1, 0.0});
  EXPECT_EQ(f.body.state().collisions, 1);
  // ... and the next hit is a new one.
  for (int k = 0; k < 10; ++k) f.moveBy({0.2, 0.0, 0.0});
  EXPECT_EQ(f.body.state().collisions, 2);
  ASSERT_EQ(f.body.contacts().size(), 2U);
  EXPECT_TRUE(f.body.contacts().back().open);
  EXPECT_GT(f.body.contacts().back().start_s, f.body.contacts().front().start_s);
}

// Sliding along a wall within the release margin, pushed into it now and then, is one contact.
TEST(RobotBody, BrushingAlongAWallIsOneContact) {
  WallFixture f;
  while (f.stops == 0) f.moveBy({0.2, 0.0, 0.0});
  const double start_y = f.body.state().position_W.y();
  const double radius = f.checker.config().radius_m;
  for (int k = 0; k < 40; ++k) {
    const double gap_m = k % 4 == 3 ? -0.02 : 0.01;  // into the wall every fourth tick, else 1 cm off it
    f.moveTo({kWallX - radius - gap_m, f.body.state().position_W.y() + 0.05, 0.0});
    ASSERT_LT(f.gapM(), 0.02) << "tick " << f.tick;
  }
  EXPECT_GT(f.body.state().position_W.y() - start_y, 1.5);
  EXPECT_GT(f.stops, 10);
  EXPECT_EQ(f.body.state().collisions, 1);
  ASSERT_EQ(f.body.contacts().size(), 1U);
  EXPECT_EQ(f.body.contacts().front().ticks, 41);
}

// A contact records where the body stopped and the checker's distance from there to the wall.
TEST(RobotBody, AContactRecordsTheCheckersDistance) {
  WallFixture f;
  f.body.setTrajectory(line(f.body.state().position_W, {kWallX + 1.0, 0.5, 0.2}, 0.0, 1.0));
  for (int k = 1; k <= 20; ++k) f.body.step(k * kTickS);
  ASSERT_EQ(f.body.contacts().size(), 1U);
  const Contact& c = f.body.contacts().front();
  EXPECT_EQ(c.position_W, f.body.state().position_W);  // it stopped there and hovered
  EXPECT_DOUBLE_EQ(c.nearest_triangle_m, f.checker.clearance(c.position_W, 1.0));
  EXPECT_NEAR(c.nearest_triangle_m, kWallX - c.position_W.x(), 1e-9);  // the wall is a plane
  EXPECT_GT(c.nearest_triangle_m, f.checker.config().radius_m);
  EXPECT_LE(c.nearest_triangle_m, f.checker.config().radius_m + CollisionChecker::kStopResolutionM);
  EXPECT_GT(c.start_s, 0.0);
  EXPECT_LT(c.start_s, 1.0);
}

TEST(RobotBody, TrajectoryAlongEveryAisleIsFree) {
  Fixture f;
  for (const scene::Aisle& aisle : f.generator.aisles()) {
    for (double z : {0.6, 1.5, 3.0}) {
      const Eigen::Vector3d a = aisle.start_W + Eigen::Vector3d(0, 0, z), b = aisle.end_W + Eigen::Vector3d(0, 0, z);
      RobotBody robot(f.checker, a, 0.0);
      robot.setTrajectory(line(a, b, 0.0, 8.0));
      for (int k = 1; k <= 90; ++k) EXPECT_NE(robot.step(k * kTickS), RobotBody::StepStatus::kCollided);
      EXPECT_EQ(robot.state().collisions, 0);
      EXPECT_LT((robot.state().position_W - b).norm(), 1e-9);
    }
  }
}

TEST(RobotBody, MotionIsContinuousAtSegmentJoints) {
  // Three quintic segments through waypoints with matched velocities: positions and velocities
  // evaluated by the body just before and after each joint agree.
  const std::vector<Eigen::Vector3d> p = {{0, 0, 1}, {1, 0.5, 1.2}, {2, 0, 1.5}, {2.5, -1, 1}};
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {0.8, 0, 0.1}, {0.3, -0.6, 0}, {0, 0, 0}};
  std::vector<PolySegment> segs;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    PolySegment s;
    s.duration_s = 1.0 + 0.25 * static_cast<double>(i);
    for (int a = 0; a < 3; ++a) {
      s.coeffs[static_cast<std::size_t>(a)] = quinticBoundary(p[i][a], v[i][a], 0, p[i + 1][a], v[i + 1][a], 0, s.duration_s);
    }
    segs.push_back(s);
  }
  const scene::TriangleMesh empty;
  const CollisionChecker free_space(empty, CollisionChecker::Config{});
  const PolyTrajectory traj(2.0, segs);
  double joint = 2.0;
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    joint += segs[i].duration_s;
    RobotBody before(free_space, p.front(), 0.0), after(free_space, p.front(), 0.0);
    before.setTrajectory(traj);
    after.setTrajectory(traj);
    constexpr double kEps = 1e-7;
    before.step(joint - kEps);
    after.step(joint + kEps);
    // Evaluated 2 eps apart: the gap is the motion in that time plus any jump at the joint.
    EXPECT_LT((before.state().position_W - after.state().position_W).norm(), kJointTolM + kJointSpeedMps * 2.0 * kEps);
    EXPECT_LT((before.state().velocity_W - after.state().velocity_W).norm(), 1e-5);
    EXPECT_LT((before.state().position_W - p[i + 1]).norm(), 1e-6);
  }
}

TEST(StartPoseSampler, SeededFreeSeparatedStarts) {
  Fixture f;
  StartPoseSampler::Config sc;
  const auto a = StartPoseSampler::sample(f.checker, f.world.bounds_W, 8, 42, sc);
  const auto b = StartPoseSampler::sample(f.checker, f.world.bounds_W, 8, 42, sc);
  ASSERT_EQ(a.size(), 8U);
  EXPECT_EQ(a, b);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(f.checker.isFree(a[i]));
    EXPECT_NEAR(a[i].z(), sc.floor_z_m + sc.height_above_floor_m, 1e-12);
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE((a[i] - a[j]).norm(), sc.min_separation_m);
  }
  EXPECT_NE(a, StartPoseSampler::sample(f.checker, f.world.bounds_W, 8, 43, sc));
}

TEST(StartPoseSampler, AConfiguredRegionOverridesTheWorldsOwn) {
  Fixture f;
  scene::World world = f.world;
  world.start_region_W = f.world.bounds_W;
  StartPoseSampler::Config sc;
  const Eigen::Vector3d lo = f.world.bounds_W.min(), hi = f.world.bounds_W.max();
  sc.region_min_m = lo;
  sc.region_max_m = Eigen::Vector3d(0.5 * (lo.x() + hi.x()), hi.y(), hi.z());  // the -x half
  const auto starts = StartPoseSampler::sampleInWorld(f.checker, world, 4, 7, sc);
  ASSERT_EQ(starts.size(), 4U);
  for (const Eigen::Vector3d& p : starts) {
    EXPECT_LE(p.x(), sc.region_max_m.x() - sc.border_m + 1e-12);
    EXPECT_NEAR(p.z(), lo.z() + sc.height_above_floor_m, 1e-12);  // the region's floor
    EXPECT_TRUE(f.checker.isFree(p));
  }
  config::Issues issues;
  sc.region_max_m.x() = sc.region_min_m.x() + 0.5;  // narrower than twice the border
  sc.validate(issues);
  EXPECT_FALSE(issues.empty());
}

}  // namespace
}  // namespace murmur::motion
