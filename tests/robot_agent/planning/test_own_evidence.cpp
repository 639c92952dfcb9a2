#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "robot_agent/planning/motion_primitives.h"
#include "robot_agent/planning/own_evidence.h"

namespace murmur::planning {
namespace {

// A 64 x 48 pinhole camera (90 degrees horizontally) at `position_W` looking along +x (optical
// z = world x, optical x = world -y, optical y = world -z), every pixel seeing a wall at
// x = wall_x_m (depth is z in C, i.e. the distance along x), or nothing (0) without a wall.
struct WallFrame {
  std::vector<std::uint16_t> depth;
  sensor::DepthImage image;

  WallFrame(const Eigen::Vector3d& position_W, double wall_x_m, bool wall = true) {
    image.camera = sensor::PinholeCamera{64, 48, 32.0, 32.0, 32.0, 24.0, 10.0};
    const auto mm = static_cast<std::uint16_t>(std::lround(1000.0 * (wall_x_m - position_W.x())));
    depth.assign(image.camera.pixelCount(), wall ? mm : std::uint16_t{0});
    image.depth_mm = depth;
    Eigen::Matrix3d R_W_C;
    R_W_C.col(0) = Eigen::Vector3d(0, -1, 0);
    R_W_C.col(1) = Eigen::Vector3d(0, 0, -1);
    R_W_C.col(2) = Eigen::Vector3d(1, 0, 0);
    image.T_W_C.linear() = R_W_C;
    image.T_W_C.translation() = position_W;
  }
};

OwnEvidence::Config everyPixel() {
  OwnEvidence::Config c;
  c.pixel_stride = 1;  // the test camera has 64 pixels across 90 degrees
  return c;
}

TEST(OwnEvidence, WhatTheCameraSawIsFreeUpToTheWallAndOccupiedAtIt) {
  OwnEvidence e(everyPixel());
  const WallFrame f({0.05, 0.05, 1.05}, 3.0);
  e.integrate(f.image, 10.0);
  EXPECT_TRUE(e.seenFree({1.0, 0.0, 1.0}, 10.0));
  EXPECT_TRUE(e.seenFree({2.8, 0.3, 1.2}, 10.0));
  EXPECT_FALSE(e.seenFree({3.05, 0.05, 1.05}, 10.0));  // the wall's cell
  EXPECT_TRUE(e.occupiedNear({2.7, 0.05, 1.05}, 0.39, 10.0));
  EXPECT_FALSE(e.occupiedNear({2.5, 0.05, 1.05}, 0.39, 10.0));
  // Behind the camera and beyond the wall: never seen.
  EXPECT_FALSE(e.seenFree({-1.0, 0.0, 1.0}, 10.0));
  EXPECT_FALSE(e.seenFree({3.5, 0.0, 1.0}, 10.0));
  // Outside the field of view (45 degrees either side): not seen.
  EXPECT_FALSE(e.seenFree({1.0, 1.6, 1.0}, 10.0));
}

TEST(OwnEvidence, AHitOutweighsLaterMissesWithinTheWindowAndIsForgottenAfterIt) {
  const OwnEvidence::Config c = everyPixel();
  OwnEvidence e(c);
  e.integrate(WallFrame({0.05, 0.05, 1.05}, 2.0).image, 0.0);
  // The wall is gone (a later frame sees nothing there): the earlier hit still holds.
  e.integrate(WallFrame({0.05, 0.05, 1.05}, 0.0, false).image, 1.0);
  EXPECT_TRUE(e.occupiedNear({2.05, 0.05, 1.05}, 0.05, 1.0));
  EXPECT_FALSE(e.seenFree({2.05, 0.05, 1.05}, 1.0));
  // After the window only the later evidence is left.
  EXPECT_FALSE(e.occupiedNear({2.05, 0.05, 1.05}, 0.05, 1.0 + c.window_s + 0.1));
  EXPECT_FALSE(e.seenFree({1.0, 0.0, 1.0}, 1.0 + c.window_s + 0.1));  // the misses are old too
}

TEST(OwnEvidence, TheBufferFollowsTheRobotWithoutAliasing) {
  const OwnEvidence::Config c = everyPixel();
  OwnEvidence e(c);
  e.integrate(WallFrame({0.05, 0.05, 1.05}, 2.0).image, 0.0);
  // One buffer extent further on, the same slots hold other world cells.
  const double shift = c.size_xy_cells * c.resolution_m;
  e.integrate(WallFrame({0.05 + shift, 0.05, 1.05}, 2.0 + shift + 1.0).image, 0.5);
  EXPECT_TRUE(e.seenFree({2.05 + shift, 0.05, 1.05}, 0.5));
  EXPECT_FALSE(e.occupiedNear({2.05, 0.05, 1.05}, 0.05, 0.5));  // overwritten, not mistaken for the new cell
  EXPECT_FALSE(e.seenFree({1.0, 0.0, 1.0}, 0.5));
  EXPECT_TRUE(e.occupiedNear({3.05 + shift, 0.05, 1.05}, 0.05, 0.5));
}

TEST(OwnEvidence, AMalformedFrameChangesNothing) {
  OwnEvidence e(OwnEvidence::Config{});
  WallFrame f({0.05, 0.05, 1.05}, 2.0);
  f.image.depth_mm = std::span<const std::uint16_t>(f.depth).first(10);
  e.integrate(f.image, 0.0);
  EXPECT_FALSE(e.seenFree({1.0, 0.0, 1.0}, 0.0));
}

TEST(OwnEvidence, AMotionIsConfirmedOnlyWhereItCanStopInsideWhatTheRobotSawFree) {
  OwnEvidence e(everyPixel());
  const Eigen::Vector3d p0(0.05, 0.05, 1.05);
  e.markFree(p0, 0.3, 0.0);  // the body
  e.integrate(WallFrame(p0, 3.0).image, 0.0);
  const MotionPrimitiveLibrary lib{MotionPrimitiveLibrary::Config{}};
  const EvidenceRule rule;
  // Straight ahead from rest to 1 m/s: 0.75 m, then 0.25 m of braking, well short of the
  // wall's 0.42 m veto: confirmed.
  int straight_fast = -1;  // 1 m/s, no turn, no climb
  for (int a = 0; a < lib.size(); ++a)
    if (lib.action(a).forward_speed_mps == 1.0 && lib.action(a).yaw_rate_radps == 0.0 && lib.action(a).climb_rate_mps == 0.0)
      straight_fast = a;
  ASSERT_GE(straight_fast, 0);
  const auto fast = lib.segment(restState(p0, 0.0), straight_fast, PrimitiveEnding::kMoving);
  ASSERT_TRUE(fast);
  EXPECT_TRUE(confirms(e, *fast, rule, 0.0, 2.0));
  // From 1.85 m closer, the same action ends 0.35 m short of the wall: not confirmed.
  const auto near_wall = lib.segment(restState(p0 + Eigen::Vector3d(1.85, 0, 0), 0.0), straight_fast, PrimitiveEnding::kMoving);
  ASSERT_TRUE(near_wall);
  EXPECT_FALSE(confirms(e, *near_wall, rule, 0.0, 2.0));
  // Backwards is where the camera never looked.
  const auto turn = lib.segment(restState(p0, M_PI), straight_fast, PrimitiveEnding::kMoving);
  ASSERT_TRUE(turn);
  EXPECT_FALSE(confirms(e, *turn, rule, 0.0, 2.0));
  EvidenceRule veto_only = rule;
  veto_only.require_seen_free = false;
  EXPECT_TRUE(confirms(e, *turn, veto_only, 0.0, 2.0));
}

}  // namespace
}  // namespace murmur::planning
