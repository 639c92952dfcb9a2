#include <cmath>

#include <gtest/gtest.h>

#include "world_sim/motion/robot_body.h"
#include "world_sim/motion/start_pose_sampler.h"
#include "world_sim/scene/procedural_warehouse.h"

namespace murmur::motion {
namespace {

constexpr double kTickS = 0.1;
constexpr double kJointTolM = 1e-9;     // position jump allowed at a joint
constexpr double kJointSpeedMps = 2.0;  // bounds the test trajectory's speed near the joints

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

}  // namespace
}  // namespace murmur::motion
