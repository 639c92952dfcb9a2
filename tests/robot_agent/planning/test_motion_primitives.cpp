#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "robot_agent/planning/motion_primitives.h"

namespace murmur::planning {
namespace {

constexpr double kJoinTol = 1e-9;         // continuity at joins (same polynomial values)
constexpr double kArcDeviationTol = 1e-3;  // quintic vs true constant-rate arc, metres
constexpr int kDenseSamples = 1000;        // samples per segment when checking limits

void expectWithinLimits(const motion::PolySegment& seg, const MotionPrimitiveLibrary::Config& c) {
  for (int i = 0; i <= kDenseSamples; ++i) {
    const motion::FlatState s = seg.evaluate(seg.duration_s * i / kDenseSamples);
    ASSERT_LE(s.velocity_mps.norm(), c.max_speed_mps);
    ASSERT_LE(s.acceleration_mps2.norm(), c.max_acceleration_mps2);
    ASSERT_LE(std::abs(s.yaw_rate_radps), c.max_yaw_rate_radps);
  }
}

TEST(MotionPrimitives, DefaultConfigIsValidAndBadValuesAreReported) {
  MotionPrimitiveLibrary::Config c;
  config::Issues ok;
  c.validate(ok);
  EXPECT_TRUE(ok.empty());
  c.duration_s = -1.0;
  c.forward_speeds_mps = {3.0};
  config::Issues bad;
  c.validate(bad);
  EXPECT_EQ(bad.all().size(), 2U);
}

// Hovering robots that may only change height would have no action at all under the slope
// rule: the config check says so instead of building an empty library.
TEST(MotionPrimitives, AConfigWithNoActionWithinTheSlopeIsReported) {
  MotionPrimitiveLibrary::Config c;
  c.forward_speeds_mps = {0.0};
  c.climb_rates_mps = {-0.3, 0.3};
  config::Issues issues;
  c.validate(issues);
  ASSERT_EQ(issues.all().size(), 1U);
  EXPECT_EQ(issues.all()[0].key, "climb_rates_mps");
  c.climb_rates_mps.push_back(0.0);
  config::Issues fixed;
  c.validate(fixed);
  EXPECT_TRUE(fixed.empty());
  EXPECT_EQ(MotionPrimitiveLibrary(c).size(), 3);  // the three yaw rates, level
}

TEST(MotionPrimitives, EveryActionIsFeasibleFromRestAndStopsAtRest) {
  const MotionPrimitiveLibrary lib{MotionPrimitiveLibrary::Config{}};
  EXPECT_EQ(lib.size(), 21);  // 27 less the 6 that climb or descend in place
  const motion::FlatState start = restState({1.0, 2.0, 1.5}, 0.3);
  for (int a = 0; a < lib.size(); ++a) {
    for (PrimitiveEnding e : {PrimitiveEnding::kMoving, PrimitiveEnding::kStop}) {
      const auto seg = lib.segment(start, a, e);
      ASSERT_TRUE(seg) << "action " << a;
      expectWithinLimits(*seg, lib.config());
      const motion::FlatState end = seg->evaluate(seg->duration_s);
      EXPECT_NEAR(end.yaw_rad, start.yaw_rad + lib.action(a).yaw_rate_radps * seg->duration_s, kJoinTol);
      if (e == PrimitiveEnding::kStop) {
        EXPECT_LT(end.velocity_mps.norm(), kJoinTol);
        EXPECT_LT(end.acceleration_mps2.norm(), kJoinTol);
        EXPECT_LT(std::abs(end.yaw_rate_radps), kJoinTol);
      }
    }
  }
}

// Fly where the camera looks: along every segment of every two-action chain (from rest, then
// moving or stopping), the robot climbs or descends no steeper than max_climb_slope allows
// against its speed along the heading, so the forward camera covers the direction of travel.
TEST(MotionPrimitives, NoSegmentClimbsOrDescendsOutsideTheSlope) {
  const MotionPrimitiveLibrary lib{MotionPrimitiveLibrary::Config{}};
  const double slope = lib.config().max_climb_slope;
  for (int a = 0; a < lib.size(); ++a) {
    EXPECT_LE(std::abs(lib.action(a).climb_rate_mps), slope * lib.action(a).forward_speed_mps + 1e-9);
  }
  double worst_excess = 0.0;
  int checked = 0;
  for (int a = 0; a < lib.size(); ++a) {
    const auto first = lib.segment(restState({0.0, 0.0, 2.0}, 0.4), a, PrimitiveEnding::kMoving);
    ASSERT_TRUE(first);
    const motion::FlatState mid = first->evaluate(first->duration_s);
    for (int b = 0; b < lib.size(); ++b) {
      for (PrimitiveEnding e : {PrimitiveEnding::kMoving, PrimitiveEnding::kStop}) {
        const auto second = lib.segment(mid, b, e);
        if (!second) continue;
        for (const motion::PolySegment* seg : {&*first, &*second}) {
          for (int i = 0; i <= 100; ++i) {
            const motion::FlatState q = seg->evaluate(seg->duration_s * i / 100);
            const double along = q.velocity_mps.x() * std::cos(q.yaw_rad) + q.velocity_mps.y() * std::sin(q.yaw_rad);
            worst_excess = std::max(worst_excess, std::abs(q.velocity_mps.z()) - slope * along);
          }
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, lib.size() * lib.size());  // most pairs are feasible
  EXPECT_LE(worst_excess, 0.01);                // m/s
}

// Random chains: continuity in position, velocity, acceleration, yaw and yaw rate at every
// join, limits respected by dense sampling, and the stopping end at rest.
TEST(MotionPrimitives, RandomChainsAreContinuousWithinLimitsAndEndAtRest) {
  const MotionPrimitiveLibrary lib{MotionPrimitiveLibrary::Config{}};
  std::mt19937 rng(7);
  int infeasible = 0, feasible = 0;
  for (int chain = 0; chain < 20; ++chain) {
    std::vector<motion::PolySegment> segs;
    motion::FlatState s = restState({0.0, 0.0, 1.0}, 0.0);
    for (int step = 0; step < 8; ++step) {
      const PrimitiveEnding e = step == 7 ? PrimitiveEnding::kStop : PrimitiveEnding::kMoving;
      std::optional<motion::PolySegment> seg;
      while (!seg) {
        seg = lib.segment(s, static_cast<int>(rng() % static_cast<unsigned>(lib.size())), e);
        (seg ? feasible : infeasible)++;
      }
      expectWithinLimits(*seg, lib.config());
      const motion::FlatState begin = seg->evaluate(0.0);
      EXPECT_LT((begin.position_m - s.position_m).norm(), kJoinTol);
      EXPECT_LT((begin.velocity_mps - s.velocity_mps).norm(), kJoinTol);
      EXPECT_LT((begin.acceleration_mps2 - s.acceleration_mps2).norm(), kJoinTol);
      EXPECT_NEAR(begin.yaw_rad, s.yaw_rad, kJoinTol);
      EXPECT_NEAR(begin.yaw_rate_radps, s.yaw_rate_radps, kJoinTol);
      EXPECT_NEAR(seg->coeffs[3][2], 0.0, kJoinTol);  // zero yaw acceleration at joins
      s = seg->evaluate(seg->duration_s);
      segs.push_back(*seg);
    }
    const motion::PolyTrajectory traj(10.0, segs);
    const motion::FlatState end = *traj.evaluate(traj.endTime());
    EXPECT_LT(end.velocity_mps.norm(), kJoinTol);
    EXPECT_LT(end.acceleration_mps2.norm(), kJoinTol);
  }
  EXPECT_GT(feasible, 4 * infeasible);  // most transitions are feasible at the default limits
}

// From a steady state on the action's arc, the quintic stays within kArcDeviationTol of the
// true arc of constant speed, yaw rate and climb rate.
TEST(MotionPrimitives, QuinticFollowsTheTrueArcFromSteadyState) {
  const MotionPrimitiveLibrary lib{MotionPrimitiveLibrary::Config{}};
  const double yaw0 = 0.7;
  const Eigen::Vector3d p0(3.0, -1.0, 2.0);
  for (int a = 0; a < lib.size(); ++a) {
    const PrimitiveAction act = lib.action(a);
    const double v = act.forward_speed_mps, w = act.yaw_rate_radps;
    motion::FlatState s;
    s.position_m = p0;
    s.yaw_rad = yaw0;
    s.yaw_rate_radps = w;
    s.velocity_mps = Eigen::Vector3d(v * std::cos(yaw0), v * std::sin(yaw0), act.climb_rate_mps);
    s.acceleration_mps2 = Eigen::Vector3d(-v * w * std::sin(yaw0), v * w * std::cos(yaw0), 0.0);
    const auto seg = lib.segment(s, a, PrimitiveEnding::kMoving);
    ASSERT_TRUE(seg);
    double worst = 0.0;
    for (int i = 0; i <= 200; ++i) {
      const double t = seg->duration_s * i / 200;
      Eigen::Vector3d arc;
      if (std::abs(w) > 1e-12) {
        arc = p0 + Eigen::Vector3d(v / w * (std::sin(yaw0 + w * t) - std::sin(yaw0)),
                                   -v / w * (std::cos(yaw0 + w * t) - std::cos(yaw0)), act.climb_rate_mps * t);
      } else {
        arc = p0 + t * s.velocity_mps;
      }
      const motion::FlatState q = seg->evaluate(t);
      worst = std::max(worst, (q.position_m - arc).norm());
      EXPECT_NEAR(q.yaw_rad, yaw0 + w * t, kJoinTol);
    }
    EXPECT_LT(worst, kArcDeviationTol) << "action " << a;
  }
}

TEST(MotionPrimitives, TightLimitsRejectAggressiveSegments) {
  MotionPrimitiveLibrary::Config c;
  c.max_acceleration_mps2 = 0.2;
  const MotionPrimitiveLibrary lib{c};
  const motion::FlatState rest = restState(Eigen::Vector3d::Zero(), 0.0);
  int rejected = 0;
  for (int a = 0; a < lib.size(); ++a)
    if (!lib.segment(rest, a, PrimitiveEnding::kMoving)) ++rejected;
  EXPECT_GT(rejected, 0);
  EXPECT_TRUE(lib.segment(rest, 4, PrimitiveEnding::kStop));  // action 4 = speed 0, no turn, no climb: hover
}

}  // namespace
}  // namespace murmur::planning
