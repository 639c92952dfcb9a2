// PlanningNode and the robot's own evidence: a plan searched ahead is confirmed again, when it is
// adopted, against what the camera saw while the search ran; a retreat along the trail flies
// only where that evidence shows the body's way free.
#include <algorithm>
#include <deque>
#include <optional>

#include <gtest/gtest.h>

#include "robot_agent/app/planning_node.h"
#include "robot_agent/planning/trail_retreat.h"
#include "tests/robot_agent/app/planning_node_fixtures.h"
#include "tests/support/wall_frame.h"

namespace murmur::robot_agent {
namespace {

using fixtures::gridConfig;
using fixtures::integrateMisses;
using fixtures::section;

// A search started ahead decides on the robot's own evidence as it was then. A wall its camera
// sees while the search runs, 0.6 m beyond where the action ends, vetoes that plan's first
// action (it flies on at speed): the node searches again from there on the newer evidence, and
// what it commands keeps the wall's veto or is a stop. Without the wall the plan is adopted.
TEST(PlanningNode, APlanSearchedAheadIsVetoedByWhatTheCameraSawMeanwhile) {
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  mapping::OccupancyGrid grid(gridConfig(), center);
  integrateMisses(grid, center, 3.0F, 3);
  const Eigen::Vector3d start = center.cast<double>() - Eigen::Vector3d(1.0, 0.0, 0.0);
  PlanningSection s = section(0.5);
  s.confirm_with_own_evidence = true;
  PlanningNode seen(s, gridConfig(), 1, 1, 42), blind(s, gridConfig(), 1, 1, 42);
  const testing::WallFrame open_ahead(start, 0.0, false);  // no returns: free along +x
  seen.observe(open_ahead.image, start, 0.0);
  blind.observe(open_ahead.image, start, 0.0);
  const ReplanOutcome first = seen.replan(grid, start, 0.0, 0.0);
  ASSERT_TRUE(first.command);
  ASSERT_TRUE(blind.replan(grid, start, 0.0, 0.0).command);
  // Both fly the same plans (planning ahead) until one's action ends flying on along +x.
  motion::PolyTrajectory plan = *first.command;
  for (int actions = 0;; ++actions) {
    ASSERT_LT(actions, 20) << "never flew on along +x";
    const double end_s = plan.startTime() + plan.segments().front().duration_s;
    if (plan.evaluate(end_s)->velocity_mps.x() > 0.4) break;
    const motion::FlatState early = *plan.evaluate(end_s - 0.5), end = *plan.evaluate(end_s);
    ASSERT_TRUE(seen.replan(grid, early.position_m, early.yaw_rad, end_s - 0.5).pending);
    ASSERT_TRUE(blind.replan(grid, early.position_m, early.yaw_rad, end_s - 0.5).pending);
    const ReplanOutcome a = seen.replan(grid, end.position_m, end.yaw_rad, end_s);
    ASSERT_TRUE(blind.replan(grid, end.position_m, end.yaw_rad, end_s).command);
    ASSERT_TRUE(a.command) << "action " << actions << " status " << planning::toString(a.status) << " vetoed " << a.vetoed;
    ASSERT_FALSE(a.vetoed || a.brake) << "action " << actions << " vetoed " << a.vetoed << " brake " << a.brake;
    plan = *a.command;
  }
  const double action_end_s = plan.startTime() + plan.segments().front().duration_s;
  const motion::FlatState at_end = *plan.evaluate(action_end_s);
  const double early_s = action_end_s - 0.5;
  const motion::FlatState at_early = *plan.evaluate(early_s);
  ASSERT_TRUE(seen.replan(grid, at_early.position_m, at_early.yaw_rad, early_s).pending);
  ASSERT_TRUE(blind.replan(grid, at_early.position_m, at_early.yaw_rad, early_s).pending);
  const double wall_x = at_end.position_m.x() + 0.6;
  const testing::WallFrame wall(at_early.position_m, wall_x);
  seen.observe(wall.image, at_early.position_m, early_s + 0.1);  // held while the search runs
  blind.observe(open_ahead.image, at_early.position_m, early_s + 0.1);

  const ReplanOutcome adopted = blind.replan(grid, at_end.position_m, at_end.yaw_rad, action_end_s);
  EXPECT_FALSE(adopted.vetoed);
  ASSERT_TRUE(adopted.command);
  EXPECT_FALSE(adopted.brake);
  const ReplanOutcome vetoed = seen.replan(grid, at_end.position_m, at_end.yaw_rad, action_end_s);
  EXPECT_TRUE(vetoed.vetoed);
  ASSERT_TRUE(vetoed.command);
  const auto farthest_x = [](const motion::PolyTrajectory& t) {
    double x = -1e9;
    for (double u = t.startTime(); u <= t.startTime() + t.segments().front().duration_s; u += 0.01)
      x = std::max(x, t.evaluate(u)->position_m.x());
    return x;
  };
  // The blind plan's first action runs into where the wall's veto would be ...
  const double veto_m = s.planner.evidence.veto_radius_m;
  EXPECT_GT(farthest_x(*adopted.command), wall_x - veto_m);
  // ... the vetoed node's command keeps out of it, or it is the stop from here.
  if (!vetoed.brake) {
    EXPECT_LT(farthest_x(*vetoed.command), wall_x - veto_m + 0.1);
  }
  EXPECT_LE((vetoed.command->evaluate(action_end_s)->position_m - at_end.position_m).norm(), 1e-9);
}

// Nothing is safe in the shared map (a tube of the trail, thinner than the escape radius), so
// after retreat_m of trail the node backs off (WithNothingSafeItBacksOffAlongItsOwnTrail). The
// trail zigzags 0.15 m sideways every 0.1 m, so no retreat chord retraces it: the chord must be
// confirmed by the robot's own evidence. A robot whose frames and body swept the way has it; one
// that never took a frame, holding a shared map that calls the same chord free, does not; along
// a straight trail the chord retraces the swept volume and needs no frame. With the retrace on,
// the robot without frames flies back through the zigzag itself, never off it.
TEST(PlanningNode, ATrailRetreatRetracesTheTrailOrFliesWhereTheRobotsOwnEvidenceShowsTheWayFree) {
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  mapping::OccupancyGrid unknown(gridConfig(), center);
  PlanningSection s = section(0.0);
  s.start_free_radius_m = 0.0;
  s.trail_free_radius_m = 0.3;
  s.confirm_with_own_evidence = true;
  struct Flown {
    std::optional<ReplanOutcome> retreat;
    std::deque<Eigen::Vector3d> trail;
  };
  const auto fly = [&](const PlanningSection& config, bool observes, double zigzag_m) {
    PlanningNode node(config, gridConfig(), 1, 1, 42);
    Flown flown;
    for (int tick = 0, step = 0; tick < 300; ++tick) {
      const double t = tick / 10.0;
      const Eigen::Vector3d at = center.cast<double>() + Eigen::Vector3d(0.1 * step, zigzag_m * (step % 2), 0.0);
      if (flown.trail.empty() || (flown.trail.back() - at).norm() > 0.05) flown.trail.push_back(at);
      if (observes) {
        const testing::WallFrame open_ahead(at, 0.0, false);  // no returns: free along +x
        node.observe(open_ahead.image, at, t);
      }
      if (!node.dueAt(t)) continue;
      ++step;  // the body crept along +x
      ReplanOutcome out = node.replan(unknown, at, 0.0, t);
      EXPECT_EQ(out.status, planning::PlannerStatus::kNoSafePlan);
      if (out.retreat) {
        flown.retreat = std::move(out);
        break;
      }
    }
    return flown;
  };
  PlanningSection straight_only = s;
  straight_only.retrace_m = 0.0;
  EXPECT_TRUE(fly(straight_only, true, 0.15).retreat);
  EXPECT_FALSE(fly(straight_only, false, 0.15).retreat);
  EXPECT_TRUE(fly(straight_only, false, 0.0).retreat);

  ASSERT_GT(s.retrace_m, 0.0) << "the retrace is on by default";
  const Flown retraced = fly(s, false, 0.15);
  ASSERT_TRUE(retraced.retreat) << "no frames, zigzag trail: it retraces";
  EXPECT_GT(retraced.retreat->retrace_m, 0.0);
  const motion::PolyTrajectory& way = *retraced.retreat->command;
  EXPECT_GE((way.evaluate(way.endTime())->position_m - way.evaluate(way.startTime())->position_m).norm(), s.retreat_m);
  constexpr double kOnTrailM = 0.05 + 1e-6;  // PlanningNode::kRetraceToleranceM
  for (double t = way.startTime(); t <= way.endTime(); t += 0.02) {
    const Eigen::Vector3d p = way.evaluate(t)->position_m;
    EXPECT_TRUE(planning::chordFollowsTrail(retraced.trail, p, p, kOnTrailM)) << "off the trail at " << p.transpose();
  }
}

}  // namespace
}  // namespace murmur::robot_agent
