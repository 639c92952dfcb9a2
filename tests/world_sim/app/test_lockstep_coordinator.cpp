#include <gtest/gtest.h>

#include "world_sim/app/lockstep_coordinator.h"

namespace murmur::world_sim {
namespace {

constexpr double kTimeout = 2.0;

LockstepCoordinator makeCoordinator() { return LockstepCoordinator(LockstepCoordinator::Config{kTimeout}); }

TEST(LockstepCoordinator, TickCompletesOnlyWhenEveryLiveRobotAcked) {
  LockstepCoordinator c = makeCoordinator();
  c.onHello(1, 1);
  c.onHello(2, 1);
  c.beginTick(1, 0.0);
  EXPECT_EQ(c.liveRobots(), (std::vector<std::uint16_t>{1, 2}));
  EXPECT_FALSE(c.tickComplete(0.1));
  c.onAck(1, 1, 1, 0.1);
  EXPECT_FALSE(c.tickComplete(0.2));
  c.onAck(2, 1, 1, 0.2);
  EXPECT_TRUE(c.tickComplete(0.2));
}

TEST(LockstepCoordinator, SilentRobotIsDeclaredDeadAfterTheTimeoutAndNoLongerAwaited) {
  LockstepCoordinator c = makeCoordinator();
  c.onHello(1, 1);
  c.onHello(2, 1);
  c.beginTick(1, 10.0);
  c.onAck(1, 1, 1, 10.1);
  EXPECT_FALSE(c.tickComplete(10.0 + kTimeout - 0.01));
  EXPECT_TRUE(c.tickComplete(10.0 + kTimeout + 0.01));
  const auto events = c.takeEvents();
  ASSERT_EQ(events.size(), 3U);  // two joins, one death
  EXPECT_EQ(events[2].kind, RobotEventKind::kDeclaredDead);
  EXPECT_EQ(events[2].robot, 2);
  EXPECT_EQ(c.records().at(2).dead_at_tick, 1U);
  c.beginTick(2, 20.0);
  EXPECT_EQ(c.liveRobots(), (std::vector<std::uint16_t>{1}));
  c.onAck(2, 1, 2, 20.0);  // a dead robot's late ack changes nothing
  EXPECT_FALSE(c.tickComplete(20.0));
}

TEST(LockstepCoordinator, HelloDuringATickJoinsAtTheNextTick) {
  LockstepCoordinator c = makeCoordinator();
  c.onHello(1, 1);
  c.beginTick(1, 0.0);
  c.onHello(2, 1);
  c.onAck(1, 1, 1, 0.0);
  EXPECT_TRUE(c.tickComplete(0.0)) << "robot 2 is not waited for before its first tick";
  c.beginTick(2, 0.1);
  EXPECT_EQ(c.liveRobots(), (std::vector<std::uint16_t>{1, 2}));
  EXPECT_EQ(c.records().at(2).joined_tick, 2U);
}

TEST(LockstepCoordinator, RestartWithANewIncarnationReplacesTheOldOne) {
  LockstepCoordinator c = makeCoordinator();
  c.onHello(1, 1);
  c.beginTick(1, 0.0);
  c.onHello(1, 2);  // restarted mid-tick: the old incarnation will never ack
  EXPECT_TRUE(c.tickComplete(0.0));
  c.onAck(1, 1, 1, 0.0);  // stale incarnation
  c.beginTick(2, 0.1);
  c.onAck(1, 2, 2, 0.1);
  EXPECT_TRUE(c.tickComplete(0.1));
  EXPECT_EQ(c.records().at(1).restarts, 1U);
  EXPECT_EQ(c.records().at(1).incarnation, 2);
}

TEST(LockstepCoordinator, AcksInOrderAreCountedAndReorderingIsFlagged) {
  LockstepCoordinator c = makeCoordinator();
  c.onHello(1, 1);
  for (std::uint32_t tick = 1; tick <= 50; ++tick) {
    c.beginTick(tick, tick);
    c.onAck(1, 1, tick, tick);
    ASSERT_TRUE(c.tickComplete(tick));
  }
  EXPECT_EQ(c.records().at(1).acked_ticks, 50U);
  EXPECT_EQ(c.records().at(1).out_of_order, 0U);
  c.beginTick(51, 51.0);
  c.onAck(1, 1, 49, 51.0);  // an old tick arriving late
  EXPECT_EQ(c.records().at(1).out_of_order, 1U);
  EXPECT_FALSE(c.tickComplete(51.0));
}

TEST(LockstepCoordinator, ByeStopsTheWait) {
  LockstepCoordinator c = makeCoordinator();
  c.onHello(1, 1);
  c.onHello(2, 1);
  c.beginTick(1, 0.0);
  c.onAck(1, 1, 1, 0.0);
  c.onBye(2, 1);
  EXPECT_TRUE(c.tickComplete(0.0));
  EXPECT_EQ(c.presentCount(), 1U);
}

}  // namespace
}  // namespace murmur::world_sim
