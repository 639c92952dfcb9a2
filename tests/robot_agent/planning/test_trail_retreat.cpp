// The way back along the robot's own trail when nothing ahead is safe.
#include <algorithm>
#include <cmath>
#include <deque>

#include <gtest/gtest.h>

#include "robot_agent/planning/trail_retreat.h"

namespace murmur::planning {
namespace {

constexpr double kTolM = 1e-9;

GridSnapshot freeGrid() { return GridSnapshot::filled(Eigen::Vector3d(-2.0, -2.0, -1.0), 0.1, {60, 40, 40}, 0.1F); }

TEST(TrailRetreat, RestToRestEndsAtTheTargetAtRestWithinTheAnalyticPeaks) {
  const Eigen::Vector3d a(1.0, 2.0, 1.5), b(0.6, 2.3, 1.2);
  const double T = 3.0, d = (b - a).norm();
  const motion::PolyTrajectory traj = restToRest(a, b, 0.7, 10.0, T);
  ASSERT_DOUBLE_EQ(traj.startTime(), 10.0);
  ASSERT_DOUBLE_EQ(traj.endTime(), 13.0);
  const motion::FlatState s0 = *traj.evaluate(10.0), s1 = *traj.evaluate(13.0);
  EXPECT_LE((s0.position_m - a).norm(), kTolM);
  EXPECT_LE((s1.position_m - b).norm(), kTolM);
  EXPECT_LE(s0.velocity_mps.norm() + s1.velocity_mps.norm(), kTolM);
  EXPECT_LE(s0.acceleration_mps2.norm() + s1.acceleration_mps2.norm(), kTolM);
  double peak_v = 0.0, peak_a = 0.0;
  for (double t = 10.0; t <= 13.0; t += 0.001) {
    const motion::FlatState s = *traj.evaluate(t);
    EXPECT_DOUBLE_EQ(s.yaw_rad, 0.7);
    // On the chord all the way.
    const Eigen::Vector3d off = (s.position_m - a) - (s.position_m - a).dot((b - a) / d) * (b - a) / d;
    EXPECT_LE(off.norm(), 1e-9);
    peak_v = std::max(peak_v, s.velocity_mps.norm());
    peak_a = std::max(peak_a, s.acceleration_mps2.norm());
  }
  EXPECT_NEAR(peak_v, 1.875 * d / T, 1e-4);
  EXPECT_NEAR(peak_a, 5.7735 * d / (T * T), 1e-3);
}

// A stop from flight, analytic: from zero acceleration the speed falls as a smoothstep, along the
// velocity, to rest at p0 + v0 T / 2, with peak deceleration 1.5 |v0| / T = the bound.
TEST(TrailRetreat, BrakeToRestStopsAlongTheVelocityWithinTheAccelerationBound) {
  motion::FlatState s;
  s.position_m = {1.0, 2.0, 1.5};
  s.velocity_mps = {0.6, -0.8, 0.0};  // 1 m/s
  s.yaw_rad = 0.3;
  s.yaw_rate_radps = 0.4;
  const double a_max = 2.0, T = 1.5 * 1.0 / a_max;
  const motion::PolyTrajectory brake = brakeToRest(s, 5.0, a_max);
  ASSERT_NEAR(brake.duration(), T, kTolM);
  const motion::FlatState s0 = *brake.evaluate(5.0), s1 = *brake.evaluate(5.0 + T);
  EXPECT_LE((s0.position_m - s.position_m).norm() + (s0.velocity_mps - s.velocity_mps).norm(), kTolM);
  EXPECT_LE(s0.acceleration_mps2.norm(), kTolM);
  EXPECT_NEAR(s0.yaw_rate_radps, 0.4, kTolM);
  EXPECT_LE((s1.position_m - (s.position_m + 0.5 * T * s.velocity_mps)).norm(), kTolM);
  EXPECT_LE(s1.velocity_mps.norm() + s1.acceleration_mps2.norm() + std::abs(s1.yaw_rate_radps), kTolM);
  EXPECT_NEAR(s1.yaw_rad, 0.3 + 0.5 * T * 0.4, kTolM);
  double peak_a = 0.0;
  for (double t = 5.0; t <= 5.0 + T; t += 0.0005) {
    const motion::FlatState x = *brake.evaluate(t);
    const Eigen::Vector3d off = (x.position_m - s.position_m) - (x.position_m - s.position_m).dot(s.velocity_mps) * s.velocity_mps;
    EXPECT_LE(off.norm(), 1e-9);                               // on the line of flight
    EXPECT_GE(x.velocity_mps.dot(s.velocity_mps), -kTolM);     // never backwards
    peak_a = std::max(peak_a, x.acceleration_mps2.norm());
  }
  EXPECT_NEAR(peak_a, a_max, 1e-3);
  // At rest already: the shortest stop, in place.
  motion::FlatState rest;
  rest.position_m = s.position_m;
  const motion::PolyTrajectory still = brakeToRest(rest, 0.0, a_max);
  EXPECT_DOUBLE_EQ(still.duration(), 0.3);
  EXPECT_LE((still.evaluate(0.3)->position_m - s.position_m).norm(), kTolM);
}

TEST(TrailRetreat, PicksTheNewestTrailPointFarEnoughWithAFreeChord) {
  GridSnapshot g = freeGrid();
  std::deque<Eigen::Vector3d> trail;
  for (int k = 0; k <= 20; ++k) trail.emplace_back(-1.0 + 0.1 * k, 0.0, 1.0);  // flew +x to (1, 0, 1)
  const Eigen::Vector3d here = trail.back();
  const auto target = trailRetreatTarget(trail, here, g, 0.5, 0.35F);
  ASSERT_TRUE(target);
  EXPECT_NEAR((*target - here).norm(), 0.5, 1e-9);  // (0.5, 0, 1): the newest point 0.5 m back
  // An obstacle on that chord: the next point further back whose chord is clear is not found
  // either (the chords share the blocked cell), so nothing.
  g.occupancy[static_cast<std::size_t>(g.linear(g.cellOf({0.75, 0.0, 1.0})))] = 0.9F;
  EXPECT_FALSE(trailRetreatTarget(trail, here, g, 0.5, 0.35F));
  // Too short a trail: nothing.
  const std::deque<Eigen::Vector3d> short_trail(trail.end() - 3, trail.end());
  EXPECT_FALSE(trailRetreatTarget(short_trail, here, freeGrid(), 0.5, 0.35F));
}

TEST(TrailRetreat, SkipsAPointWhoseChordCutsThroughAnObstacle) {
  GridSnapshot g = freeGrid();
  // Flew +x then turned +y around a corner: the newest far point's chord cuts the corner.
  std::deque<Eigen::Vector3d> trail;
  for (int k = 0; k <= 10; ++k) trail.emplace_back(0.1 * k, 0.0, 1.0);
  for (int k = 1; k <= 4; ++k) trail.emplace_back(1.0, 0.1 * k, 1.0);
  const Eigen::Vector3d here = trail.back();  // (1, 0.4, 1)
  g.occupancy[static_cast<std::size_t>(g.linear(g.cellOf({0.75, 0.25, 1.0})))] = 0.9F;  // the corner
  const auto target = trailRetreatTarget(trail, here, g, 0.5, 0.35F);
  ASSERT_TRUE(target);
  EXPECT_GE((*target - here).norm(), 0.5);
  const Eigen::Vector3i blocked = g.cellOf({0.75, 0.25, 1.0});
  for (int k = 0; k <= 100; ++k) EXPECT_NE(g.cellOf(here + (*target - here) * (k / 100.0)), blocked);
}

TEST(TrailRetreat, SkipsAPointWhoseChordTheSecondOpinionRejects) {
  std::deque<Eigen::Vector3d> trail;
  for (int k = 0; k <= 20; ++k) trail.emplace_back(-1.0 + 0.1 * k, 0.0, 1.0);  // flew +x to (1, 0, 1)
  const Eigen::Vector3d here = trail.back();
  // The shared map is free everywhere; the second opinion accepts only chords ending at x <= 0.
  std::vector<Eigen::Vector3d> asked;
  const ChordConfirmed up_to_origin = [&](const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) {
    EXPECT_EQ(from_W, here);
    asked.push_back(to_W);
    return to_W.x() <= 1e-9;
  };
  const auto target = trailRetreatTarget(trail, here, freeGrid(), 0.5, 0.35F, {}, up_to_origin);
  ASSERT_TRUE(target);
  EXPECT_NEAR(target->x(), 0.0, 1e-9);  // the newest point it accepts
  EXPECT_EQ(asked.size(), 6U);          // 0.5, 0.4, ..., 0.0: newest first, past 0.5 m
  const ChordConfirmed never = [](const Eigen::Vector3d&, const Eigen::Vector3d&) { return false; };
  EXPECT_FALSE(trailRetreatTarget(trail, here, freeGrid(), 0.5, 0.35F, {}, never));
}

TEST(TrailRetreat, AChordRetracesTheTrailOnlyWhereItStaysOnIt) {
  // Flew +x to (1, 0, 1), then +y to (1, 1, 1).
  std::deque<Eigen::Vector3d> trail;
  for (int k = 0; k <= 10; ++k) trail.emplace_back(0.1 * k, 0.0, 1.0);
  for (int k = 1; k <= 10; ++k) trail.emplace_back(1.0, 0.1 * k, 1.0);
  const Eigen::Vector3d here = trail.back();
  EXPECT_TRUE(chordFollowsTrail(trail, here, {1.0, 0.4, 1.0}, 0.05));   // back along the last leg
  EXPECT_TRUE(chordFollowsTrail(trail, here, {1.0, 0.0, 1.0}, 0.05));   // to the corner
  EXPECT_FALSE(chordFollowsTrail(trail, here, {0.5, 0.0, 1.0}, 0.05));  // across the corner
  EXPECT_FALSE(chordFollowsTrail(trail, here, {1.0, 0.4, 1.2}, 0.05));  // 0.2 m above it
  EXPECT_TRUE(chordFollowsTrail(trail, here, {1.0, 0.4, 1.04}, 0.05));  // within the tolerance
  EXPECT_FALSE(chordFollowsTrail({}, here, {1.0, 0.4, 1.0}, 0.05));
  EXPECT_FALSE(chordFollowsTrail(trail, here, {1.0, 0.4, 1.0}, 0.0));
}

TEST(TrailRetreat, NeverBacksOffToWhereAnEarlierRetreatStarted) {
  // Flew +x to A = (1, 0, 1), stuck there, retreated to B = (0.5, 0, 1), stuck again.
  std::deque<Eigen::Vector3d> trail;
  for (int k = 0; k <= 20; ++k) trail.emplace_back(-1.0 + 0.1 * k, 0.0, 1.0);
  for (int k = 1; k <= 5; ++k) trail.emplace_back(1.0 - 0.1 * k, 0.0, 1.0);
  const Eigen::Vector3d a(1.0, 0.0, 1.0), b = trail.back();
  const auto without = trailRetreatTarget(trail, b, freeGrid(), 0.5, 0.35F);
  ASSERT_TRUE(without);
  EXPECT_LE((*without - a).norm(), 1e-9);  // the newest point 0.5 m away is A itself
  const auto with = trailRetreatTarget(trail, b, freeGrid(), 0.5, 0.35F, {a});
  ASSERT_TRUE(with);
  EXPECT_GE((*with - a).norm(), 0.5);
  EXPECT_GE((*with - b).norm(), 0.5);
  EXPECT_NEAR(with->x(), 0.0, 1e-9);  // further back along the way it came
}

// Straight back off a contact: the full distance when the way is free, the longest free share
// of it otherwise, nothing when even half of it is blocked.
TEST(TrailRetreat, AContactBacksStraightOffAsFarAsTheWayBackIsFree) {
  const Eigen::Vector3d stop(1.0, 0.0, 1.0);
  const Eigen::Vector3d way = Eigen::Vector3d(1.0, 0.0, 0.5).normalized();
  GridSnapshot grid = freeGrid();
  const std::optional<Eigen::Vector3d> full = contactBackOffTarget(stop, way, grid, 0.6, 0.35F);
  ASSERT_TRUE(full);
  EXPECT_LE((*full - (stop - 0.6 * way)).norm(), kTolM);
  // Something 0.58 m straight back: 3/4 of 0.6 m (0.45 m) still fits, the full chord does not.
  const Eigen::Vector3d behind = stop - 0.58 * way;
  grid.occupancy[static_cast<std::size_t>(grid.linear(grid.cellOf(behind)))] = 1.0F;
  const std::optional<Eigen::Vector3d> part = contactBackOffTarget(stop, way, grid, 0.6, 0.35F);
  ASSERT_TRUE(part);
  EXPECT_LE((*part - (stop - 0.45 * way)).norm(), kTolM);
  // Blocked at 0.2 m: no share of the way is free.
  grid.occupancy[static_cast<std::size_t>(grid.linear(grid.cellOf(stop - 0.2 * way)))] = 1.0F;
  EXPECT_FALSE(contactBackOffTarget(stop, way, grid, 0.6, 0.35F));
  EXPECT_FALSE(contactBackOffTarget(stop, way, freeGrid(), 0.0, 0.35F));  // off
}

/// Appends points every 0.1 m from `a` to `b` (b included, a not unless the trail is empty).
void line(std::deque<Eigen::Vector3d>& trail, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const int n = static_cast<int>(std::round((b - a).norm() / 0.1));
  if (trail.empty()) trail.push_back(a);
  for (int k = 1; k <= n; ++k) trail.push_back(a + (b - a) * (static_cast<double>(k) / n));
}

double pathLength(const std::vector<Eigen::Vector3d>& path) {
  double m = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) m += (path[i] - path[i - 1]).norm();
  return m;
}

constexpr double kRetraceTolM = 0.05;

TEST(TrailRetreat, ARetraceFliesBackDownTheShaftItClimbedAndRoundTheCorner) {
  // Along a tunnel (x, 5 m), then up a shaft (z, 5 m); the robot at the shaft's top.
  std::deque<Eigen::Vector3d> trail;
  line(trail, {0, 0, 1}, {5, 0, 1});
  line(trail, {5, 0, 1}, {5, 0, 6});
  const std::vector<Eigen::Vector3d> down = trailRetracePath(trail, 4.0, 2 * kRetraceTolM, kRetraceTolM);
  ASSERT_EQ(down.size(), 2U) << "one straight leg down the shaft";
  EXPECT_LE((down.front() - Eigen::Vector3d(5, 0, 6)).norm(), kTolM);
  EXPECT_LE((down.back() - Eigen::Vector3d(5, 0, 2)).norm(), 1e-6) << "4 m of path back";
  // 7 m: down the shaft and 2 m back along the tunnel, the corner kept (a chord across it
  // would leave the swept volume).
  const std::vector<Eigen::Vector3d> round = trailRetracePath(trail, 7.0, 2 * kRetraceTolM, kRetraceTolM);
  ASSERT_EQ(round.size(), 3U);
  EXPECT_LE((round[1] - Eigen::Vector3d(5, 0, 1)).norm(), 1e-6);
  EXPECT_LE((round[2] - Eigen::Vector3d(3, 0, 1)).norm(), 1e-6);
  EXPECT_LE(pathLength(round), 7.0 + 1e-9);
  for (std::size_t i = 1; i < round.size(); ++i) EXPECT_TRUE(chordFollowsTrail(trail, round[i - 1], round[i], kRetraceTolM));
}

TEST(TrailRetreat, ARetraceAfterAnEarlierRetraceGoesOnIntoTheOlderTrail) {
  // Tunnel, shaft climbed, an earlier retrace down 3 m, and the climb back up to the top: the
  // newest trail walked backwards goes down and then up again (the earlier retrace reversed);
  // the way back must instead leave it where it crosses the older trail and go on down the
  // shaft and into the tunnel.
  std::deque<Eigen::Vector3d> trail;
  line(trail, {0, 0, 1}, {5, 0, 1});
  line(trail, {5, 0, 1}, {5, 0, 5});
  line(trail, {5, 0.01, 5}, {5, 0.01, 2});
  line(trail, {5, 0.02, 2}, {5, 0.02, 5});
  const std::vector<Eigen::Vector3d> path = trailRetracePath(trail, 6.0, 2 * kRetraceTolM, kRetraceTolM);
  ASSERT_GE(path.size(), 2U);
  EXPECT_LE((path.back() - Eigen::Vector3d(3, 0, 1)).norm(), 0.15) << path.back().transpose();
  EXPECT_LE(pathLength(path), 6.0 + 1e-9);
  for (std::size_t i = 1; i < path.size(); ++i) EXPECT_TRUE(chordFollowsTrail(trail, path[i - 1], path[i], kRetraceTolM));
}

TEST(TrailRetreat, NoRetraceWithoutATrail) {
  EXPECT_TRUE(trailRetracePath({}, 4.0, 0.1, kRetraceTolM).empty());
  EXPECT_TRUE(trailRetracePath({Eigen::Vector3d(1, 2, 3)}, 4.0, 0.1, kRetraceTolM).empty());
  std::deque<Eigen::Vector3d> trail;
  line(trail, {0, 0, 1}, {2, 0, 1});
  EXPECT_TRUE(trailRetracePath(trail, 0.0, 0.1, kRetraceTolM).empty()) << "no length, no way back";
}

TEST(TrailRetreat, ARetracePathStopsAtRestAtEveryWaypointWithinItsPeakSpeed) {
  const std::vector<Eigen::Vector3d> waypoints{{5, 0, 6}, {5, 0, 1}, {3, 0, 1}};
  constexpr double kPeak = 0.3125;  // 1.875 x 0.5 m / 3 s, the straight retreat's
  const motion::PolyTrajectory t = restToRestPath(waypoints, 0.7, 10.0, kPeak, 0.5);
  ASSERT_EQ(t.segments().size(), 2U);
  EXPECT_NEAR(t.duration(), 1.875 * 5.0 / kPeak + 1.875 * 2.0 / kPeak, 1e-9);
  double at = 10.0;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const motion::FlatState s = *t.evaluate(std::min(at, t.endTime()));
    EXPECT_LE((s.position_m - waypoints[i]).norm(), 1e-9) << "waypoint " << i;
    EXPECT_LE(s.velocity_mps.norm(), 1e-9) << "at rest at waypoint " << i;
    EXPECT_NEAR(s.yaw_rad, 0.7, 1e-12);
    if (i + 1 < waypoints.size()) at += t.segments()[i].duration_s;
  }
  double fastest = 0.0;
  for (double time = 10.0; time <= t.endTime(); time += 0.01) fastest = std::max(fastest, t.evaluate(time)->velocity_mps.norm());
  EXPECT_LE(fastest, kPeak + 1e-6);
  EXPECT_GE(fastest, 0.99 * kPeak);
}

}  // namespace
}  // namespace murmur::planning
