#include <gtest/gtest.h>

#include "robot_agent/planning/plan_supervisor.h"

namespace murmur::planning {
namespace {

ReplanInput at(double now_s, PlannerStatus status) {
  ReplanInput in;
  in.now_s = now_s;
  in.status = status;
  in.has_plan = status == PlannerStatus::kPlanned;
  return in;
}

TEST(PlanSupervisor, APlanIsAdoptedAndAnEscapePlanMarked) {
  PlanSupervisor s(PlanSupervisor::Config{});
  EXPECT_EQ(s.decide(at(0.0, PlannerStatus::kPlanned)).action, ReplanAction::kAdopt);
  EXPECT_EQ(s.state(), SupervisorState::kExploring);
  ReplanInput escape = at(1.5, PlannerStatus::kPlanned);
  escape.escape = true;
  EXPECT_EQ(s.decide(escape).state, SupervisorState::kEscaping);
}

TEST(PlanSupervisor, NothingSafeAndNotFlyingRetreatsIfItCanElseKeepsAndRetries) {
  PlanSupervisor s(PlanSupervisor::Config{});
  ReplanInput in = at(0.0, PlannerStatus::kNoSafePlan);
  in.retreat_available = true;
  EXPECT_EQ(s.decide(in).action, ReplanAction::kRetreat);
  EXPECT_EQ(s.state(), SupervisorState::kRetreating);
  in.retreat_available = false;
  const ReplanDecision d = s.decide(in);
  EXPECT_EQ(d.action, ReplanAction::kKeep);
  EXPECT_DOUBLE_EQ(d.retry_s, s.config().retry_s);
}

TEST(PlanSupervisor, AFailedSearchWhileFlyingBrakesUnlessUnconfirmedAndNotLeadingCloser) {
  PlanSupervisor confirmed(PlanSupervisor::Config{});
  ReplanInput in = at(0.0, PlannerStatus::kNoPlanInBudget);
  in.flying = true;
  EXPECT_EQ(confirmed.decide(in).action, ReplanAction::kBrake);
  EXPECT_EQ(confirmed.state(), SupervisorState::kBraking);
  PlanSupervisor::Config c;
  c.brake_on_failure = false;
  PlanSupervisor unconfirmed(c);
  EXPECT_EQ(unconfirmed.decide(in).action, ReplanAction::kKeep);
  in.status = PlannerStatus::kNoSafePlan;
  EXPECT_EQ(unconfirmed.decide(in).action, ReplanAction::kKeep);  // the plan does not lead closer
  in.plan_leads_closer = true;
  EXPECT_EQ(unconfirmed.decide(in).action, ReplanAction::kBrake);
}

TEST(PlanSupervisor, WithoutAPlanForGiveUpAfterSItIsStuckUntilAPlanComes) {
  PlanSupervisor s(PlanSupervisor::Config{});
  ASSERT_EQ(s.decide(at(0.0, PlannerStatus::kPlanned)).action, ReplanAction::kAdopt);
  for (double t = 0.5; t < s.config().give_up_after_s; t += 0.5)
    ASSERT_FALSE(s.decide(at(t, PlannerStatus::kNoSafePlan)).stuck) << t;
  const ReplanDecision stuck = s.decide(at(s.config().give_up_after_s, PlannerStatus::kNoSafePlan));
  EXPECT_TRUE(stuck.stuck);
  EXPECT_EQ(stuck.state, SupervisorState::kGivingUp);
  // Stuck, it neither retreats nor brakes.
  ReplanInput flying = at(s.config().give_up_after_s + 0.5, PlannerStatus::kNoSafePlan);
  flying.flying = true;
  flying.retreat_available = true;
  EXPECT_EQ(s.decide(flying).action, ReplanAction::kKeep);
  EXPECT_FALSE(s.decide(at(40.0, PlannerStatus::kPlanned)).stuck);
  EXPECT_FALSE(s.decide(at(40.5, PlannerStatus::kNoSafePlan)).stuck);
}

TEST(PlanSupervisor, PinnedItHoldsAndNothingToGainIsDone) {
  PlanSupervisor s(PlanSupervisor::Config{});
  ReplanInput pinned = at(0.0, PlannerStatus::kPlanned);
  pinned.pinned = true;
  const ReplanDecision hold = s.decide(pinned);
  EXPECT_EQ(hold.action, ReplanAction::kHold);
  EXPECT_TRUE(hold.stuck && hold.pinned);
  const ReplanDecision done = s.decide(at(1.0, PlannerStatus::kNothingToGain));
  EXPECT_EQ(done.state, SupervisorState::kDone);
  EXPECT_FALSE(done.stuck);  // done is not stuck, however long it has had no plan
  EXPECT_DOUBLE_EQ(done.retry_s, s.config().done_recheck_s);
  EXPECT_FALSE(s.decide(at(100.0, PlannerStatus::kNothingToGain)).stuck);
}

TEST(PlanSupervisor, StandingStillForStallAfterSMustLeaveTurningAndDoneDoNot) {
  PlanSupervisor s(PlanSupervisor::Config{});
  const Eigen::Vector3d p(1.0, 2.0, 1.0);
  for (double t = 0.0; t < s.config().stall_after_s; t += 0.5) ASSERT_FALSE(s.watch(p, 0.0, t)) << t;
  const std::optional<LeaveRegion> leave = s.watch(p + Eigen::Vector3d(0.1, 0, 0), 0.1, s.config().stall_after_s);
  ASSERT_TRUE(leave);
  EXPECT_EQ(leave->centre_W, p);
  EXPECT_DOUBLE_EQ(leave->radius_m, s.config().stall_radius_m);
  EXPECT_EQ(s.decide(at(10.0, PlannerStatus::kPlanned)).state, SupervisorState::kStalled);
  // Turning away (more than stall_yaw_rad) starts the watch again.
  EXPECT_FALSE(s.watch(p, 0.5, 10.5));
  // Done clears it: standing still is right then.
  for (double t = 11.0; t < 21.0; t += 0.5) s.watch(p, 0.5, t);
  ASSERT_TRUE(s.leave());
  s.decide(at(21.0, PlannerStatus::kNothingToGain));
  EXPECT_FALSE(s.leave());
  EXPECT_FALSE(s.watch(p, 0.5, 21.5));
}

TEST(PlanSupervisor, TurningBackAndForthBetweenWaysAlreadyFacedIsAStall) {
  PlanSupervisor s(PlanSupervisor::Config{});
  const double stall = s.config().stall_after_s;
  const Eigen::Vector3d p(1.0, 2.0, 1.0);
  // Two ways 0.8 rad apart, each faced at t = 0 and 0.5 s; then back and forth between them.
  ASSERT_FALSE(s.watch(p, 0.7, 0.0));
  ASSERT_FALSE(s.watch(p, 1.5, 0.5));
  double t = 1.0;
  for (int i = 0; t < 0.5 + stall; t += 0.5, ++i) ASSERT_FALSE(s.watch(p, i % 2 ? 0.75 : 1.45, t)) << t;
  const std::optional<LeaveRegion> leave = s.watch(p, 0.7, t);
  ASSERT_TRUE(leave) << "oscillating between ways already faced for stall_after_s";
  EXPECT_EQ(leave->centre_W, p);
}

TEST(PlanSupervisor, TurningSteadilyToNewWaysIsNotAStallUntilAllAroundWasFaced) {
  PlanSupervisor s(PlanSupervisor::Config{});
  const double stall = s.config().stall_after_s;
  const Eigen::Vector3d p(1.0, 2.0, 1.0);
  // 0.5 rad/s in place, a watch every 0.5 s: a new way (0.25 rad on) at every second watch.
  double t = 0.0, yaw = 0.0;
  for (; yaw < 2.0 * M_PI + 0.3; t += 0.5, yaw += 0.25) ASSERT_FALSE(s.watch(p, yaw, t)) << "yaw " << yaw;
  // All around faced: turning on brings nothing new, so it stalls stall_after_s later.
  bool stalled = false;
  for (const double until = t + stall + 1.0; t < until && !stalled; t += 0.5, yaw += 0.25)
    stalled = s.watch(p, yaw, t).has_value();
  EXPECT_TRUE(stalled);
  // Moving out of the ball starts afresh.
  EXPECT_FALSE(s.watch(p + Eigen::Vector3d(1.0, 0, 0), yaw, t));
}

}  // namespace
}  // namespace murmur::planning
