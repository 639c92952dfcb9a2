// PlanningNode: planning ahead on the worker is planning at the action's end, and cells the
// robot's own view leaves uncertain are settled.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "robot_agent/app/planning_node.h"
#include "tests/robot_agent/app/planning_node_fixtures.h"
#include "tests/support/contact_region.h"

namespace murmur::robot_agent {
namespace {

using fixtures::gridConfig;
using fixtures::integrateMisses;
using fixtures::section;

constexpr double kSameTrajectoryTolM = 1e-12;  // the same computation: bit for bit in practice
TEST(PlanningNode, PlanningAheadGivesThePlanOfPlanningAtTheActionsEnd) {
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  mapping::OccupancyGrid grid(gridConfig(), center);
  integrateMisses(grid, center, 3.0F, 3);  // a known free ball of 3 m, unknown beyond
  const Eigen::Vector3d start = center.cast<double>();

  PlanningNode ahead(section(0.5), gridConfig(), 1, 1, 42);
  PlanningNode at_end(section(0.0), gridConfig(), 1, 1, 42);
  const ReplanOutcome first_a = ahead.replan(grid, start, 0.0, 0.0);
  const ReplanOutcome first_b = at_end.replan(grid, start, 0.0, 0.0);
  ASSERT_TRUE(first_a.command && first_b.command);
  ASSERT_EQ(first_a.actions, first_b.actions);
  const motion::PolyTrajectory& plan = *first_a.command;
  const double action_end_s = plan.startTime() + plan.segments().front().duration_s;

  // The node planning ahead starts its search half a second early, from the plan's state then.
  const double early_s = action_end_s - 0.5;
  EXPECT_FALSE(ahead.dueAt(early_s - 0.1));
  ASSERT_TRUE(ahead.dueAt(early_s));
  const motion::FlatState at_early = *plan.evaluate(early_s);
  const ReplanOutcome started = ahead.replan(grid, at_early.position_m, at_early.yaw_rad, early_s);
  EXPECT_TRUE(started.pending);
  EXPECT_FALSE(started.command);
  EXPECT_FALSE(ahead.dueAt(action_end_s - 0.1));  // nothing to do until the action ends

  const motion::FlatState at_action_end = *plan.evaluate(action_end_s);
  ASSERT_TRUE(ahead.dueAt(action_end_s));
  ASSERT_TRUE(at_end.dueAt(action_end_s));
  const ReplanOutcome a = ahead.replan(grid, at_action_end.position_m, at_action_end.yaw_rad, action_end_s);
  const ReplanOutcome b = at_end.replan(grid, at_action_end.position_m, at_action_end.yaw_rad, action_end_s);
  EXPECT_FALSE(a.pending);
  ASSERT_TRUE(a.command && b.command);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_DOUBLE_EQ(a.reward, b.reward);
  EXPECT_DOUBLE_EQ(a.command->startTime(), action_end_s);
  for (double t = a.command->startTime(); t <= a.command->endTime(); t += 0.05)
    EXPECT_LE((a.command->evaluate(t)->position_m - b.command->evaluate(t)->position_m).norm(), kSameTrajectoryTolM);
  // Continuous at the switch: the new plan starts where the old one is at that instant.
  EXPECT_LE((a.command->evaluate(action_end_s)->position_m - at_action_end.position_m).norm(), kSameTrajectoryTolM);
}

TEST(PlanningNode, CellsItsOwnViewLeavesUncertainAreSettledUntilSeenFree) {
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  mapping::OccupancyGrid grid(gridConfig(), center);
  integrateMisses(grid, center, 2.0F, 3);  // known free to 2 m
  PlanningSection s;
  s.planner.mcts.iterations = 50;
  PlanningNode node(s, gridConfig(), 1, 1, 7);
  // Facing +x: the view reaches the unknown beyond 2 m, which the "sensor" (this test) never
  // resolves. After the replan those cells count as occupied.
  // Oracle: the cells the reward's own beams from this pose find uncertain, on the same grid.
  const planning::GridSnapshot before = planning::GridSnapshotBuilder(gridConfig()).build(grid);
  const planning::InformationReward information(s.planner.information);
  std::vector<std::int64_t> expected;
  information.uncertainCells(before, {center.cast<double>(), 0.0}, expected);
  std::sort(expected.begin(), expected.end());
  expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
  ASSERT_GT(expected.size(), 100U);

  node.replan(grid, center.cast<double>(), 0.0, 0.0);
  const planning::GridSnapshot& snap = node.snapshot();
  ASSERT_EQ(snap.origin_W, before.origin_W);
  std::size_t settled = 0;
  for (std::size_t i = 0; i < snap.occupancy.size(); ++i) settled += snap.occupancy[i] == 1.0F;
  EXPECT_EQ(settled, expected.size());  // those and nothing else (the grid holds no hits)
  for (const std::int64_t i : expected) EXPECT_EQ(snap.occupancy[static_cast<std::size_t>(i)], 1.0F);

  // Seen free since (misses out to 3 m ahead): free again, none overridden; the others stay.
  integrateMisses(grid, center, 3.0F, 4, 0.5F);
  const planning::GridSnapshot later = planning::GridSnapshotBuilder(gridConfig()).build(grid);
  node.replan(grid, center.cast<double>(), M_PI, 10.0);
  int freed = 0;
  for (const std::int64_t i : expected) {
    const auto k = static_cast<std::size_t>(i);
    if (later.occupancy[k] < 0.35F) {
      EXPECT_EQ(snap.occupancy[k], later.occupancy[k]);
      ++freed;
    } else if (later.occupancy[k] == 0.5F) {
      EXPECT_EQ(snap.occupancy[k], 1.0F);
    }
  }
  EXPECT_GT(freed, 0);
}

}  // namespace
}  // namespace murmur::robot_agent

namespace murmur::robot_agent {
namespace {

TEST(PlanningNode, ARobotStoppedShortOfItsPlanNeverPlansIntoWhatStoppedIt) {
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  mapping::OccupancyGrid grid(gridConfig(), center);
  integrateMisses(grid, center, 3.0F, 3);  // known free all around: the map holds no obstacle
  PlanningSection s = section(0.0);
  PlanningNode node(s, gridConfig(), 1, 1, 7);
  // Fly action by action until an action ends 1 m or more from the start (so the trail behind
  // the robot leads somewhere), then stop half-way through that action (an unseen obstacle).
  ReplanOutcome out = node.replan(grid, center.cast<double>(), 0.0, 0.0);
  ASSERT_TRUE(out.command);
  motion::PolyTrajectory plan = *out.command;
  double action_end_s = plan.startTime() + plan.segments().front().duration_s;
  for (int actions = 0; (plan.evaluate(action_end_s)->position_m - center.cast<double>()).norm() < 1.0; ++actions) {
    ASSERT_LT(actions, 20) << "the planner never moved 1 m away";
    const motion::FlatState at = *plan.evaluate(action_end_s);
    out = node.replan(grid, at.position_m, at.yaw_rad, action_end_s);
    ASSERT_TRUE(out.command) << planning::toString(out.status);
    plan = *out.command;
    action_end_s = plan.startTime() + plan.segments().front().duration_s;
  }
  const motion::FlatState stop = *plan.evaluate(0.5 * (plan.startTime() + action_end_s));
  ASSERT_GT(stop.velocity_mps.norm(), 0.1);
  ASSERT_GT((plan.evaluate(action_end_s)->position_m - stop.position_m).norm(), 2.0 * s.bumper.stale_m);

  const ReplanOutcome next = node.replan(grid, stop.position_m, stop.yaw_rad, action_end_s);
  ASSERT_EQ(node.contacts().known().size(), 1U);
  const planning::ContactMap::Contact& contact = node.contacts().known()[0];
  EXPECT_LT((contact.stop_W - stop.position_m).norm(), 1e-12);
  // The way it tried to go: the plan's chord over a few centimetres.
  EXPECT_GT(contact.direction_W.dot(stop.velocity_mps.normalized()), 0.99);
  // The oracle: every point that could have stopped the body (brute force) is occupied now.
  const double body_m = s.bumper.body_radius_m;
  const std::vector<Eigen::Vector3d> region =
      testing::contactRegionSamples(stop.position_m, contact.direction_W, body_m, s.bumper.reach_m, 2000, 5);
  ASSERT_GT(region.size(), 1500U);
  const planning::GridSnapshot& snap = node.snapshot();
  for (const Eigen::Vector3d& o : region)
    ASSERT_EQ(snap.occupancy[static_cast<std::size_t>(snap.linear(snap.cellOf(o)))], 1.0F) << o.transpose();
  // Nothing ahead is safe now: it backs straight off, away from all of those points.
  ASSERT_TRUE(next.command) << planning::toString(next.status);
  EXPECT_TRUE(next.retreat);
  const Eigen::Vector3d back_W = next.command->evaluate(next.command->endTime())->position_m;
  EXPECT_NEAR((back_W - stop.position_m).norm(), s.bumper.back_off_m, 1e-9);
  EXPECT_GT((stop.position_m - back_W).normalized().dot(contact.direction_W), 1.0 - 1e-9);
  const auto keepsClear = [&](const motion::PolyTrajectory& flown) {
    for (double t = flown.startTime(); t <= flown.endTime(); t += 0.05)
      for (const Eigen::Vector3d& o : region) ASSERT_GT((flown.evaluate(t)->position_m - o).norm(), body_m) << "t " << t;
  };
  keepsClear(*next.command);
  // From where the retreat ends, the next plan keeps clear of them as well.
  const double back_s = next.command->endTime();
  const motion::FlatState back = *next.command->evaluate(back_s);
  const ReplanOutcome after = node.replan(grid, back.position_m, back.yaw_rad, back_s);
  ASSERT_TRUE(after.command) << planning::toString(after.status);
  EXPECT_FALSE(after.retreat);  // a plan, not another retreat
  keepsClear(*after.command);
  EXPECT_EQ(node.contacts().contacts(), 1);
}

// A robot that never moves, whatever it is told (pinned by something its map does not hold):
// each command that left it where it was is a hit; after give_up_after_hits of them at that
// spot it commands nothing more and reports that it cannot move on.
TEST(PlanningNode, ARobotStoppedAgainAndAgainAtOneSpotStopsCommandingAndIsStuck) {
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  mapping::OccupancyGrid grid(gridConfig(), center);
  integrateMisses(grid, center, 3.0F, 3);
  PlanningSection s = section(0.0);
  PlanningNode node(s, gridConfig(), 1, 1, 7);
  const Eigen::Vector3d p = center.cast<double>();
  int commands = 0;
  bool pinned = false;
  for (int tick = 0; tick < 200 && !pinned; ++tick) {  // 20 s at 10 Hz
    const double t = tick / 10.0;
    if (!node.dueAt(t)) continue;
    const ReplanOutcome out = node.replan(grid, p, 0.0, t);
    pinned = out.pinned;
    if (pinned) {
      EXPECT_TRUE(out.stuck);
      EXPECT_FALSE(out.command);
    } else if (out.command) {
      ++commands;
    }
  }
  ASSERT_TRUE(pinned);
  EXPECT_GE(node.contacts().hitsAt(p), s.give_up_after_hits);
  EXPECT_LE(commands, s.give_up_after_hits + 1);  // the first plan, then one per hit at most
  // It stays so: later replans command nothing, and search no more.
  for (double t = 30.0; t < 40.0; t += 0.5)
    if (node.dueAt(t)) {
      const ReplanOutcome later = node.replan(grid, p, 0.0, t);
      EXPECT_FALSE(later.command) << "t " << t;
      EXPECT_TRUE(later.pinned) << "t " << t;
      EXPECT_EQ(later.iterations, 0) << "t " << t;
    }
}

/// A robot in a known free ball whose only action creeps forward at 4 cm/s (as under a slab
/// it barely clears): no plan ever gets the bumper's stale_m ahead of a body stopped at once.
/// It has planned once, from the ball's centre at t = 0.
class CreepingPlan : public ::testing::Test {
 protected:
  static PlanningSection creeping() {
    PlanningSection s = section(0.5);
    s.planner.primitives.forward_speeds_mps = {0.04};
    s.planner.primitives.yaw_rates_radps = {0.0};
    s.planner.primitives.climb_rates_mps = {0.0};
    s.planner.guided.end_speeds_mps = {};  // its only action is the creep
    return s;
  }
  void SetUp() override {
    integrateMisses(grid, center.cast<float>(), 3.0F, 3);
    const ReplanOutcome first = node.replan(grid, center, 0.0, 0.0);
    ASSERT_TRUE(first.command) << planning::toString(first.status);
    plan = *first.command;
  }
  /// The first time from t_s on (0.05 s steps) at which the node has a replan due.
  double nextDue(double t_s) const {
    while (!node.dueAt(t_s)) t_s += 0.05;
    return t_s;
  }

  const Eigen::Vector3d center{0.0, 0.0, 1.5};
  mapping::OccupancyGrid grid{gridConfig(), center.cast<float>()};
  const PlanningSection s = creeping();
  PlanningNode node{s, gridConfig(), 1, 1, 7};
  motion::PolyTrajectory plan;
};

// Stopped at once on a creeping plan, the body stays within stale_m of the plan, but it is
// lag_s and more behind the plan's time by the next replan: a contact. It plans from rest
// where it stands, not from the plan's state, and never again into what stopped it.
TEST_F(CreepingPlan, ABodyStoppedAtOnceIsACatchAndItPlansFromRestWhereItStands) {
  const Eigen::Vector3d& p = center;
  const double t = nextDue(0.0);
  const double ahead_m = (plan.evaluate(t)->position_m - p).norm();
  ASSERT_GT(ahead_m, s.bumper.lag_min_m);
  ASSERT_LT(ahead_m, s.bumper.stale_m);  // the case the offset alone misses
  const ReplanOutcome next = node.replan(grid, p, 0.0, t);
  ASSERT_EQ(node.contacts().contacts(), 1);
  EXPECT_GT(node.contacts().known()[0].direction_W.x(), 0.99);  // it tried to go forward
  EXPECT_FALSE(next.pending);  // no search from the plan's state ahead
  // Forward is the only way, and it is blocked: it backs straight off, from rest where it is.
  ASSERT_TRUE(next.command) << planning::toString(next.status);
  EXPECT_TRUE(next.retreat);
  const motion::FlatState from = *next.command->evaluate(next.command->startTime());
  EXPECT_LT((from.position_m - p).norm(), 1e-12);
  EXPECT_LT(from.velocity_mps.norm(), 1e-12);
  EXPECT_NEAR(next.command->evaluate(next.command->endTime())->position_m.x(), p.x() - s.bumper.back_off_m, 1e-9);
}

// Planning ahead: on its plan when the search started, then stopped. By the time the search
// is taken the body is lag_s behind the plan but within stale_m of it, and the search's start
// is too: that plan is stale all the same, and is not commanded.
TEST_F(CreepingPlan, APlanSearchedAheadIsDroppedWhenTheBodyStoppedWhileItRan) {
  const double early_s = nextDue(0.0);
  const motion::FlatState there = *plan.evaluate(early_s);  // on its plan, then stopped here
  ASSERT_TRUE(node.replan(grid, there.position_m, there.yaw_rad, early_s).pending);
  const double take_s = nextDue(early_s);
  ASSERT_GE(take_s - early_s, s.bumper.lag_s);
  ASSERT_LT((plan.evaluate(take_s)->position_m - there.position_m).norm(), s.bumper.stale_m);
  const ReplanOutcome taken = node.replan(grid, there.position_m, there.yaw_rad, take_s);
  EXPECT_EQ(node.contacts().contacts(), 1);
  EXPECT_FALSE(taken.command);
  EXPECT_FALSE(taken.pending);
}

/// Flies `node` action by action over `grid` from `start` until an action ends moving (>= 0.3
/// m/s) at least `from_start_m` from the start with at least `rest_m` of plan left; returns that
/// plan and the action's end time.
std::pair<motion::PolyTrajectory, double> flyUntilMoving(PlanningNode& node, const mapping::OccupancyGrid& grid,
                                                         const Eigen::Vector3d& start, double from_start_m,
                                                         double rest_m) {
  const auto restLength = [](const motion::PolyTrajectory& p, double from_s) {
    double length = 0.0;
    for (double t = from_s; t + 0.01 <= p.endTime(); t += 0.01)
      length += (p.evaluate(t + 0.01)->position_m - p.evaluate(t)->position_m).norm();
    return length;
  };
  ReplanOutcome out = node.replan(grid, start, 0.0, 0.0);
  EXPECT_TRUE(out.command);
  motion::PolyTrajectory plan = out.command.value_or(motion::PolyTrajectory{});
  for (int actions = 0; actions < 30 && !plan.empty(); ++actions) {
    const double t_end = plan.startTime() + plan.segments().front().duration_s;
    const motion::FlatState at = *plan.evaluate(t_end);
    if (at.velocity_mps.norm() >= 0.3 && (at.position_m - start).norm() >= from_start_m && restLength(plan, t_end) >= rest_m)
      return {plan, t_end};
    out = node.replan(grid, at.position_m, at.yaw_rad, t_end);
    if (!out.command) break;
    plan = *out.command;
  }
  ADD_FAILURE() << "never flew fast enough far enough";
  return {plan, 0.0};
}

/// Marks the cells at `points` occupied: hits by beams within each point's cell (no misses
/// elsewhere), enough to pass from the free clamp.
void markOccupied(mapping::OccupancyGrid& grid, const std::vector<Eigen::Vector3d>& points) {
  for (int hit = 0; hit < 6; ++hit)
    for (const Eigen::Vector3d& p : points) grid.integrateBeam(p.cast<float>(), p.cast<float>(), true);
}

// Flying its plan when the map newly shows something just beside it (nothing is safe from there,
// even at the escape radius): with something on the plan's way ahead too, it brakes rather than
// fly on into it; with nothing ahead, the plan leads away and it flies on.
TEST(PlanningNode, WithNoSafePlanItBrakesOnlyWhenThePlanItFliesLeadsCloserToAnObstacle) {
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  mapping::OccupancyGrid before(gridConfig(), center);
  integrateMisses(before, center, 3.0F, 3);
  const PlanningSection s = section(0.0);
  const Eigen::Vector3d start = center.cast<double>();
  // Out of the launch sphere (carved free) by more than the side obstacle's offset.
  const double from_start_m = s.start_free_radius_m + 0.5;
  PlanningNode ahead_node(s, gridConfig(), 1, 1, 7), side_node(s, gridConfig(), 1, 1, 7);
  const auto [plan, t_end] = flyUntilMoving(ahead_node, before, start, from_start_m, 1.0);
  ASSERT_GT(t_end, 0.0);
  const auto [same_plan, same_end] = flyUntilMoving(side_node, before, start, from_start_m, 1.0);
  ASSERT_EQ(same_end, t_end);  // the same computation
  const motion::FlatState at = *plan.evaluate(t_end);
  const Eigen::Vector3d lateral = Eigen::Vector3d(-at.velocity_mps.y(), at.velocity_mps.x(), 0.0).normalized();  // z x v
  // Within the escape radius of the robot's cell whichever cells the points fall in.
  const std::vector<Eigen::Vector3d> beside_W{at.position_m + 0.15 * lateral, at.position_m + 0.2 * lateral};
  const Eigen::Vector3d end_W = plan.evaluate(plan.endTime())->position_m;
  ASSERT_GT((end_W - start).norm(), from_start_m);

  mapping::OccupancyGrid side = before;
  markOccupied(side, beside_W);
  mapping::OccupancyGrid ahead = side;
  std::vector<Eigen::Vector3d> wall;
  for (double dx = -0.2; dx <= 0.2; dx += 0.1)
    for (double dy = -0.2; dy <= 0.2; dy += 0.1)
      for (double dz = -0.2; dz <= 0.2; dz += 0.1) wall.push_back(end_W + Eigen::Vector3d(dx, dy, dz));
  markOccupied(ahead, wall);

  const ReplanOutcome braked = ahead_node.replan(ahead, at.position_m, at.yaw_rad, t_end);
  ASSERT_EQ(braked.status, planning::PlannerStatus::kNoSafePlan);
  ASSERT_TRUE(braked.command);
  EXPECT_TRUE(braked.brake);
  EXPECT_FALSE(braked.retreat);
  const motion::PolyTrajectory& stop = *braked.command;
  const motion::FlatState s0 = *stop.evaluate(t_end), s1 = *stop.evaluate(stop.endTime());
  EXPECT_LE((s0.position_m - at.position_m).norm() + (s0.velocity_mps - at.velocity_mps).norm(), 1e-9);
  EXPECT_LE(s1.velocity_mps.norm(), 1e-9);
  for (double t = t_end; t <= stop.endTime(); t += 0.01)
    EXPECT_GT((stop.evaluate(t)->position_m - end_W).norm(), 0.5) << "t " << t;  // the plan went right into it

  const ReplanOutcome flown_on = side_node.replan(side, at.position_m, at.yaw_rad, t_end);
  ASSERT_EQ(flown_on.status, planning::PlannerStatus::kNoSafePlan);
  EXPECT_FALSE(flown_on.command);  // keeps flying the plan, away from what is beside it
  ASSERT_TRUE(side_node.currentPlan());
  EXPECT_EQ(side_node.currentPlan()->endTime(), plan.endTime());
}

// Closer to a surface than the planner's radius but not the escape radius: the plan it gets
// comes from the escape search, and says so; a robot with room all round plans normally.
TEST(PlanningNode, APlanFromTheEscapeSearchIsMarkedAsOne) {
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  mapping::OccupancyGrid grid(gridConfig(), center);
  integrateMisses(grid, center, 3.0F, 3);
  const Eigen::Vector3d launch = center.cast<double>();
  const Eigen::Vector3d near_W = launch + Eigen::Vector3d(1.55, 0.05, 0.05);  // a cell centre, outside the carved launch sphere
  markOccupied(grid, {near_W + Eigen::Vector3d(0.4, 0.0, 0.0)});  // 0.4 m: inside 0.5, outside 0.35
  PlanningNode node(section(0.0), gridConfig(), 1, 1, 3);
  const ReplanOutcome first = node.replan(grid, launch, 0.0, 0.0);
  ASSERT_TRUE(first.command);
  EXPECT_FALSE(first.escape);
  const ReplanOutcome near = node.replan(grid, near_W, M_PI, 10.0);
  ASSERT_EQ(near.status, planning::PlannerStatus::kPlanned);
  ASSERT_TRUE(near.command);
  EXPECT_TRUE(near.escape);
}

// The stall watchdog: a robot whose only action is a hover is planned to hover again and again
// while it has views to reach. After stall_after_s of that its searches must leave where it
// stands, which nothing can: no safe plan, no command, and after give_up_after_s it is stuck.
// Put somewhere else, it is free to hover again; turning in place it is never made to leave.
TEST(PlanningNode, ARobotWhosePlansKeepItInPlaceMustLeaveAndIsStuckIfItCannot) {
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  mapping::OccupancyGrid grid(gridConfig(), center);
  integrateMisses(grid, center, 3.0F, 3);
  PlanningSection s = section(0.0);
  s.planner.primitives.forward_speeds_mps = {0.0};
  s.planner.primitives.yaw_rates_radps = {0.0};
  s.planner.primitives.climb_rates_mps = {0.0};
  s.planner.guided.end_speeds_mps = {};  // no action down the distance field either
  s.stall_after_s = 5.0;
  s.give_up_after_s = 8.0;
  PlanningNode node(s, gridConfig(), 1, 1, 7);
  const Eigen::Vector3d p = center.cast<double>();
  std::optional<double> left_at_s, stuck_at_s;
  for (int tick = 0; tick < 200 && !stuck_at_s; ++tick) {  // 20 s at 10 Hz
    const double t = tick / 10.0;
    if (!node.dueAt(t)) continue;
    const ReplanOutcome out = node.replan(grid, p, 0.0, t);
    if (!left_at_s && !out.left) {
      ASSERT_EQ(out.status, planning::PlannerStatus::kPlanned) << "t " << t;  // a hover with somewhere to go
      ASSERT_TRUE(out.command) << "t " << t;
      continue;
    }
    if (!left_at_s) {
      left_at_s = t;
      EXPECT_GE(t, s.stall_after_s);
      EXPECT_LT(t, s.stall_after_s + 4.5);  // within one plan of three 1.5 s hovers
      EXPECT_LT((out.left->centre_W - p).norm(), 1e-12);
      EXPECT_DOUBLE_EQ(out.left->radius_m, s.stall_radius_m);
    }
    ASSERT_TRUE(out.left) << "t " << t;
    EXPECT_EQ(out.status, planning::PlannerStatus::kNoSafePlan) << "t " << t;
    EXPECT_FALSE(out.command) << "t " << t;  // no trail to retreat along
    if (out.stuck) stuck_at_s = t;
  }
  ASSERT_TRUE(left_at_s);
  ASSERT_TRUE(stuck_at_s);
  EXPECT_GE(*stuck_at_s, s.give_up_after_s);
  // Elsewhere, the watch starts again: a hover is allowed.
  const ReplanOutcome moved = node.replan(grid, p + Eigen::Vector3d(0.5, 0.0, 0.0), 0.0, 30.0);
  EXPECT_FALSE(moved.left);
  EXPECT_EQ(moved.status, planning::PlannerStatus::kPlanned);
  // Turning in place to look around is not standing still: 20 s at 0.3 rad/s (not yet all
  // around), never made to leave. PlanSupervisor's tests cover turning on past a full turn.
  PlanningNode turning(s, gridConfig(), 1, 1, 7);
  for (int tick = 0; tick < 200; ++tick) {
    const double t = tick / 10.0;
    if (turning.dueAt(t)) {
      EXPECT_FALSE(turning.replan(grid, p, 0.3 * t, t).left) << "t " << t;
    }
  }
}

// Boxed in by unknown space (nothing known free, not even its own volume), every replan fails;
// after give_up_after_s of that the robot is told it cannot move on, and a plan clears it.
TEST(PlanningNode, ARobotWithoutAPlanForGiveUpAfterSIsStuckUntilItFindsOne) {
  constexpr double kGiveUpS = 8.0;
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  mapping::OccupancyGrid unknown(gridConfig(), center);
  PlanningSection s = section(0.0);
  s.start_free_radius_m = 0.0;
  s.give_up_after_s = kGiveUpS;
  PlanningNode node(s, gridConfig(), 1, 1, 42);
  const Eigen::Vector3d start = center.cast<double>();
  int failed = 0;
  int stuck = 0;
  for (int tick = 0; tick < 160; ++tick) {  // 16 s at 10 Hz
    const double t = tick / 10.0;
    if (!node.dueAt(t)) continue;
    const ReplanOutcome out = node.replan(unknown, start, 0.0, t);
    ASSERT_EQ(out.status, planning::PlannerStatus::kNoSafePlan) << "t " << t;
    EXPECT_EQ(out.stuck, t >= kGiveUpS) << "t " << t;  // failing since the first replan, at t = 0
    ++failed;
    stuck += out.stuck ? 1 : 0;
  }
  EXPECT_GE(failed, 3);
  EXPECT_GE(stuck, 1);
  // Space around it turns out free (e.g. a teammate's map): it plans again and is no longer stuck.
  mapping::OccupancyGrid free_ball(gridConfig(), center);
  integrateMisses(free_ball, center, 3.0F, 3);
  int tick = 160;
  while (!node.dueAt(tick / 10.0)) ++tick;
  const double t = tick / 10.0;
  const ReplanOutcome planned = node.replan(free_ball, start, 0.0, t);
  ASSERT_TRUE(planned.command);
  EXPECT_FALSE(planned.stuck);
  // give_up_after_s 0: never stuck.
  PlanningSection never = s;
  never.give_up_after_s = 0.0;
  PlanningNode patient(never, gridConfig(), 1, 1, 42);
  for (int k = 0; k < 160; ++k) {
    if (const double u = k / 10.0; patient.dueAt(u)) {
      EXPECT_FALSE(patient.replan(unknown, start, 0.0, u).stuck);
    }
  }
}

// Pressed into a tube of known free space (its own trail) with nothing safe ahead, it flies
// back along the trail, rest to rest, once the trail is long enough.
TEST(PlanningNode, WithNothingSafeItBacksOffAlongItsOwnTrail) {
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  mapping::OccupancyGrid unknown(gridConfig(), center);
  PlanningSection s = section(0.0);
  s.start_free_radius_m = 0.0;
  s.trail_free_radius_m = 0.3;  // a tube thinner than the escape radius: nothing is safe in it
  PlanningNode node(s, gridConfig(), 1, 1, 42);
  std::optional<ReplanOutcome> retreat;
  Eigen::Vector3d at = center.cast<double>();
  double retreat_s = 0.0;
  for (int tick = 0, step = 0; tick < 300 && !retreat; ++tick) {
    const double t = tick / 10.0;
    if (!node.dueAt(t)) continue;
    at = center.cast<double>() + Eigen::Vector3d(0.1 * step++, 0.0, 0.0);  // the body crept along +x
    ReplanOutcome out = node.replan(unknown, at, 0.0, t);
    ASSERT_EQ(out.status, planning::PlannerStatus::kNoSafePlan);
    if (out.retreat) {
      retreat = std::move(out);
      retreat_s = t;
    } else {
      EXPECT_FALSE(out.command);
      EXPECT_LT(at.x() - center.x(), s.retreat_m + 1e-9);  // no retreat while the trail is shorter
    }
  }
  ASSERT_TRUE(retreat && retreat->command);
  const motion::PolyTrajectory& back = *retreat->command;
  const motion::FlatState first = *back.evaluate(retreat_s), last = *back.evaluate(back.endTime());
  EXPECT_LE((first.position_m - at).norm(), 1e-9);
  EXPECT_LE(first.velocity_mps.norm() + last.velocity_mps.norm(), 1e-9);
  EXPECT_GE(at.x() - last.position_m.x(), s.retreat_m - 1e-9);  // back along the trail
  EXPECT_GE(last.position_m.x(), center.x() - 1e-9);
  for (double t = back.startTime(); t <= back.endTime(); t += 0.05)
    EXPECT_LE(std::hypot(back.evaluate(t)->position_m.y(), back.evaluate(t)->position_m.z() - center.z()), 1e-6);
  EXPECT_DOUBLE_EQ(back.endTime() - back.startTime(), s.retreat_duration_s);
}

}  // namespace
}  // namespace murmur::robot_agent
