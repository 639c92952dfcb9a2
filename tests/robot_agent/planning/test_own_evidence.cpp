#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "robot_agent/planning/motion_primitives.h"
#include "robot_agent/planning/own_evidence.h"
#include "robot_agent/planning/trail_retreat.h"
#include "tests/support/wall_frame.h"

namespace murmur::planning {
namespace {

using testing::WallFrame;

/// The action flying straight ahead at 1 m/s (no turn, no climb); -1 if the library has none.
int straightFast(const MotionPrimitiveLibrary& lib) {
  for (int a = 0; a < lib.size(); ++a)
    if (lib.action(a).forward_speed_mps == 1.0 && lib.action(a).yaw_rate_radps == 0.0 && lib.action(a).climb_rate_mps == 0.0)
      return a;
  return -1;
}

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
  e.markFree(p0, 0.75, 0.0);  // the launch site (planning.start_free_radius_m)
  e.integrate(WallFrame(p0, 3.0).image, 0.0);
  const MotionPrimitiveLibrary lib{MotionPrimitiveLibrary::Config{}};
  const EvidenceRule rule;
  // Straight ahead from rest to 1 m/s: 0.75 m, then 0.375 m of braking, well short of the
  // wall's 0.42 m veto: confirmed.
  const int straight_fast = straightFast(lib);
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

// A robot that finds itself inside a hit's veto ball (the surface came into view after it
// stopped there) may still hover, turn in place and back off; it may not come closer.
TEST(OwnEvidence, InsideAVetoBallTheBodyMayStayTurnAndMoveAwayButNotCloser) {
  OwnEvidence e(everyPixel());
  const Eigen::Vector3d p0(0.05, 0.05, 1.05);
  e.markFree(p0, 0.75, 0.0);
  e.integrate(WallFrame(p0, 3.0).image, 0.0);  // the wall's cells at x in [3.0, 3.1)
  const Eigen::Vector3d inside = p0 + Eigen::Vector3d(2.6, 0.0, 0.0);  // 0.4 m from the wall's cell centres
  ASSERT_LT(e.hitClearance(inside, 0.42, 0.0), 0.42);
  const MotionPrimitiveLibrary lib{MotionPrimitiveLibrary::Config{}};
  const EvidenceRule rule;
  int hover = -1, turn = -1, slow_ahead = -1;
  for (int a = 0; a < lib.size(); ++a) {
    const PrimitiveAction& m = lib.action(a);
    if (m.climb_rate_mps != 0.0) continue;
    if (m.forward_speed_mps == 0.0 && m.yaw_rate_radps == 0.0) hover = a;
    if (m.forward_speed_mps == 0.0 && m.yaw_rate_radps > 0.0) turn = a;
    if (m.forward_speed_mps == 0.5 && m.yaw_rate_radps == 0.0) slow_ahead = a;
  }
  ASSERT_GE(hover, 0);
  ASSERT_GE(turn, 0);
  ASSERT_GE(slow_ahead, 0);
  for (const int a : {hover, turn}) {
    const auto seg = lib.segment(restState(inside, 0.0), a, PrimitiveEnding::kMoving);
    ASSERT_TRUE(seg);
    EXPECT_TRUE(confirms(e, *seg, rule, 0.0, 2.0)) << "action " << a;
  }
  // Towards the wall: closer than it stands now.
  const auto ahead = lib.segment(restState(inside, 0.0), slow_ahead, PrimitiveEnding::kMoving);
  ASSERT_TRUE(ahead);
  EXPECT_FALSE(confirms(e, *ahead, rule, 0.0, 2.0));
  // Away from it, backwards along space the camera saw free (a flight that ends at rest).
  const motion::PolySegment back = restToRest(inside, inside - Eigen::Vector3d(0.6, 0.0, 0.0), 0.0, 0.0, 1.5).segments().front();
  EXPECT_TRUE(confirms(e, back, rule, 0.0, 2.0));
}

// The stop a confirmation checks is the one the robot flies (brakeToRest: 0.75 v^2 / a, a
// smooth stop), not the idealised v^2 / 2a: a wall whose veto lies between the two ends
// rejects the action.
TEST(OwnEvidence, TheStopCheckedIsTheStopTheRobotFlies) {
  OwnEvidence e(everyPixel());
  const Eigen::Vector3d p0(0.05, 0.05, 1.05);
  e.markFree(p0, 0.3, 0.0);
  const WallFrame wall(p0, 3.05);  // hits in the cells centred on x = 3.05
  e.integrate(wall.image, 0.0);
  const MotionPrimitiveLibrary lib{MotionPrimitiveLibrary::Config{}};
  const int straight_fast = straightFast(lib);
  ASSERT_GE(straight_fast, 0);
  const double a_brake = 2.0;
  const EvidenceRule rule;
  const auto seg = lib.segment(restState(p0 + Eigen::Vector3d(1.52, 0, 0), 0.0), straight_fast, PrimitiveEnding::kMoving);
  ASSERT_TRUE(seg);
  const motion::FlatState end = seg->evaluate(seg->duration_s);
  const double v = end.velocity_mps.norm();
  ASSERT_GT(v, 0.5);
  const motion::PolyTrajectory stop = brakeToRest(end, 0.0, a_brake);
  const double flown_end_x = stop.evaluate(stop.duration())->position_m.x();
  const double ideal_end_x = end.position_m.x() + v * v / (2.0 * a_brake);
  ASSERT_LT(3.05 - flown_end_x, rule.veto_radius_m);  // the flown stop ends inside the veto
  ASSERT_GT(3.05 - ideal_end_x, rule.veto_radius_m);  // the idealised one would not
  EXPECT_FALSE(confirms(e, *seg, rule, 0.0, a_brake));
  // 0.2 m further back the flown stop ends outside the veto too: confirmed.
  const auto back = lib.segment(restState(p0 + Eigen::Vector3d(1.32, 0, 0), 0.0), straight_fast, PrimitiveEnding::kMoving);
  ASSERT_TRUE(back);
  EXPECT_TRUE(confirms(e, *back, rule, 0.0, a_brake));
}

// The body's whole volume moves through space the robot saw, not only its centre: along a lane
// of seen-free cells narrower than the body (a door jamb beside the robot that the camera never
// saw leaves such a lane), the action is refused; along one wider than the body it is not.
TEST(OwnEvidence, TheWholeBodyMustMoveThroughSpaceTheRobotSawFree) {
  const MotionPrimitiveLibrary lib{MotionPrimitiveLibrary::Config{}};
  const int straight_fast = straightFast(lib);
  ASSERT_GE(straight_fast, 0);
  const Eigen::Vector3d p0(0.05, 0.05, 1.05);
  const auto seg = lib.segment(restState(p0, 0.0), straight_fast, PrimitiveEnding::kMoving);
  ASSERT_TRUE(seg);
  // A lane along +x of the given radius, seen free (1.2 m of flight plus braking fit in 2 m).
  const auto lane = [&](double radius_m) {
    OwnEvidence e(everyPixel());
    for (double x = -0.5; x <= 2.5; x += 0.05) e.markFree(p0 + Eigen::Vector3d(x, 0, 0), radius_m, 0.0);
    return e;
  };
  EvidenceRule rule;
  ASSERT_DOUBLE_EQ(rule.seen_free_radius_m, 0.3);
  const OwnEvidence narrow = lane(0.2), wide = lane(0.36);
  EXPECT_FALSE(confirms(narrow, *seg, rule, 0.0, 2.0)) << "cells 0.2-0.3 m beside the path were never seen";
  EXPECT_TRUE(confirms(wide, *seg, rule, 0.0, 2.0));
  EXPECT_TRUE(narrow.seenFreeAround(p0, 0.15, 0.1, 0.0));
  EXPECT_FALSE(narrow.seenFreeAround(p0, 0.3, 0.1, 0.0));
  // A body of 0.15 m fits the narrow lane; radius 0 checks the centre's cell only.
  rule.seen_free_radius_m = 0.15;
  EXPECT_TRUE(confirms(narrow, *seg, rule, 0.0, 2.0));
  rule.seen_free_radius_m = 0.0;
  EXPECT_TRUE(confirms(narrow, *seg, rule, 0.0, 2.0));
  // Evidence past the window is forgotten.
  EXPECT_FALSE(wide.seenFreeAround(p0, 0.3, 0.1, wide.config().window_s + 1.0));
}

// What a camera that stopped and turned has seen of its new heading: a slab at its own height,
// wide but two cells thin (the cells just above and below its body lie outside its field of
// view). The body's disc at its height must be seen free, not the cells above and below it.
TEST(OwnEvidence, TheBodyMustBeSeenFreeAtItsOwnHeightNotAboveAndBelow) {
  const MotionPrimitiveLibrary lib{MotionPrimitiveLibrary::Config{}};
  const int straight_fast = straightFast(lib);
  ASSERT_GE(straight_fast, 0);
  const Eigen::Vector3d p0(0.05, 0.05, 1.0);  // on a cell boundary: the layers at 0.95 and 1.05
  const auto seg = lib.segment(restState(p0, 0.0), straight_fast, PrimitiveEnding::kMoving);
  ASSERT_TRUE(seg);
  OwnEvidence slab(everyPixel());
  for (double x = -0.5; x <= 2.5; x += 0.05)
    for (double y = -0.4; y <= 0.4 + 1e-9; y += 0.05) slab.markFree(p0 + Eigen::Vector3d(x, y, 0), 0.12, 0.0);
  ASSERT_FALSE(slab.seenFree(p0 + Eigen::Vector3d(0, 0, 0.15), 0.0));  // the layer above was never seen
  EvidenceRule rule;
  ASSERT_DOUBLE_EQ(rule.seen_free_half_height_m, 0.1);
  EXPECT_TRUE(slab.seenFreeAround(p0, 0.3, 0.1, 0.0));
  EXPECT_TRUE(confirms(slab, *seg, rule, 0.0, 2.0));
  // A sphere of the body (half height 0.3) would ask for the unseen layers and never move off.
  rule.seen_free_half_height_m = 0.3;
  EXPECT_FALSE(confirms(slab, *seg, rule, 0.0, 2.0));
  // The disc is as wide as the body: a slab narrower than it is refused.
  OwnEvidence strip(everyPixel());
  for (double x = -0.5; x <= 2.5; x += 0.05)
    for (double y = -0.05; y <= 0.05 + 1e-9; y += 0.05) strip.markFree(p0 + Eigen::Vector3d(x, y, 0), 0.12, 0.0);  // 0.3 m wide
  rule.seen_free_half_height_m = 0.1;
  EXPECT_FALSE(confirms(strip, *seg, rule, 0.0, 2.0));
}

TEST(OwnEvidence, AWayBackStaysInSeenFreeSpaceAndMovesOnlyAwayFromWhatTheCameraSaw) {
  // The camera at the origin saw a wall at x = 1; the body's trail came along -x to there.
  const Eigen::Vector3d camera(0.05, 0.05, 1.05);
  OwnEvidence e(everyPixel());
  for (double x = -2.0; x <= 0.7; x += 0.05) e.markFree(camera + Eigen::Vector3d(x, 0, 0), 0.36, 0.0);
  e.integrate(WallFrame(camera, 1.0).image, 0.0);
  EvidenceRule rule;
  const Eigen::Vector3d here = camera + Eigen::Vector3d(0.65, 0, 0);  // 0.35 m from the wall's cells
  ASSERT_LT(e.hitClearance(here, rule.veto_radius_m, 0.0), rule.veto_radius_m);
  ASSERT_TRUE(e.seenFreeAround(here, rule.seen_free_radius_m, rule.seen_free_half_height_m, 0.0));
  const auto flight = [&](const Eigen::Vector3d& to) { return restToRest(here, to, 0.0, 0.0, 3.0).segments().front(); };
  // Back along the trail: away from the wall, through space seen free. The forward rule takes
  // it too (inside the wall's veto ball it only forbids coming closer).
  const motion::PolySegment back = flight(camera + Eigen::Vector3d(-1.0, 0, 0));
  EXPECT_TRUE(confirmsWayBack(e, back, rule, 0.0));
  EXPECT_TRUE(confirms(e, back, rule, 0.0, 2.0));
  // Towards the wall: closer than it is now.
  EXPECT_FALSE(confirmsWayBack(e, flight(camera + Eigen::Vector3d(0.78, 0, 0)), rule, 0.0));
  // Sideways out of the field of view: never seen, refused though it comes no closer.
  EXPECT_FALSE(confirmsWayBack(e, flight(camera + Eigen::Vector3d(0.65, 1.5, 0)), rule, 0.0));
  // With the wall at least the veto radius away, the way back keeps the veto radius.
  EXPECT_DOUBLE_EQ(e.hitClearance(camera, rule.veto_radius_m, 0.0), rule.veto_radius_m);
  EXPECT_NEAR(e.hitClearance(here, 1.0, 0.0), 0.35, 1e-9);  // the wall's cell centres lie at x = 1.05
  // Old evidence is forgotten: the same way back is no longer confirmed.
  EXPECT_FALSE(confirmsWayBack(e, back, rule, e.config().window_s + 1.0));
}

}  // namespace
}  // namespace murmur::planning
