#include <gtest/gtest.h>

#include "robot_agent/sharing/team_sync.h"

namespace murmur::sharing {
namespace {

constexpr std::uint16_t kSelf = 1;
auto holdsNothing = [](std::uint16_t) { return false; };

StoreDigest digest(std::uint64_t count, std::uint64_t value) { return StoreDigest::fromParts(count, value); }

/// Robot 2's report that it merged `seq` of robot 1 (incarnation 1) and holds these digests of it.
PeerReport reportOf(std::uint16_t robot, std::uint16_t incarnation, std::uint32_t seq, StoreDigest components,
                    StoreDigest contributions) {
  PeerReport r;
  r.robot = robot;
  r.incarnation = incarnation;
  OwnerView v;
  v.robot = kSelf;
  v.incarnation = 1;
  v.last_seq = seq;
  v.components = components;
  v.contributions = contributions;
  r.views.push_back(v);
  return r;
}

TEST(TeamSync, ANewTeammateGetsOneResendAfterTheJoinDelay) {
  TeamSync sync(TeamSync::Config{}, kSelf, 1);
  sync.heard(2, 1, 10.0);
  sync.heard(3, 1, 10.2);
  EXPECT_FALSE(sync.due(10.5, holdsNothing).resend_own);
  const TeamSync::Actions a = sync.due(11.3, [](std::uint16_t) { return true; });
  EXPECT_TRUE(a.resend_own);  // both joiners served by one re-send
  EXPECT_TRUE(a.return_to.empty()) << "a first incarnation has nothing to get back";
  EXPECT_FALSE(sync.due(12.0, holdsNothing).resend_own);
  sync.heard(2, 1, 13.0);  // the same incarnation again: nothing new
  EXPECT_FALSE(sync.due(20.0, holdsNothing).resend_own);
  EXPECT_EQ(sync.resends(), 1U);
}

TEST(TeamSync, ARestartedTeammateGetsItsOwnDataBack) {
  TeamSync sync(TeamSync::Config{}, kSelf, 1);
  sync.heard(2, 1, 0.0);
  (void)sync.due(2.0, holdsNothing);
  sync.heard(2, 2, 5.0);
  const TeamSync::Actions a = sync.due(6.5, [](std::uint16_t r) { return r == 2; });
  EXPECT_TRUE(a.resend_own);
  ASSERT_EQ(a.return_to.size(), 1U);
  EXPECT_EQ(a.return_to[0], 2);
  EXPECT_EQ(sync.returns(), 1U);
}

TEST(TeamSync, ALastingMismatchAtAKnownSeqTriggersAResendWithBackOff) {
  TeamSync::Config config;
  config.grace_s = 3.0;
  config.min_interval_s = 5.0;
  TeamSync sync(config, kSelf, 1);
  sync.heard(2, 1, 0.0);
  (void)sync.due(2.0, holdsNothing);
  sync.recordSent(7, digest(10, 111), digest(12, 222));
  // Agreement: nothing to do.
  sync.onReport(reportOf(2, 1, 7, digest(10, 111), digest(12, 222)), 3.0);
  EXPECT_FALSE(sync.due(30.0, holdsNothing).resend_own);
  // A report at a seq without a snapshot is not judged.
  sync.onReport(reportOf(2, 1, 6, digest(9, 1), digest(12, 222)), 31.0);
  EXPECT_FALSE(sync.due(40.0, holdsNothing).resend_own);
  // Robot 2 lost a component it should hold by seq 7.
  sync.onReport(reportOf(2, 1, 7, digest(9, 100), digest(12, 222)), 41.0);
  EXPECT_FALSE(sync.due(42.0, holdsNothing).resend_own) << "within the grace period";
  EXPECT_TRUE(sync.due(44.5, holdsNothing).resend_own);
  sync.onReport(reportOf(2, 1, 7, digest(9, 100), digest(12, 222)), 45.0);
  EXPECT_FALSE(sync.due(48.0, holdsNothing).resend_own) << "back-off: no second re-send within the interval";
  EXPECT_TRUE(sync.due(60.0, holdsNothing).resend_own) << "the interval doubled to 10 s";
  EXPECT_EQ(sync.mismatchResends(), 2U);
  // Agreement again resets everything.
  sync.onReport(reportOf(2, 1, 7, digest(10, 111), digest(12, 222)), 61.0);
  EXPECT_FALSE(sync.due(200.0, holdsNothing).resend_own);
}

TEST(TeamSync, ATeammateStuckBehindTheNewestSnapshotGetsAResend) {
  TeamSync::Config config;
  config.grace_s = 3.0;
  TeamSync sync(config, kSelf, 1);
  sync.heard(2, 1, 0.0);
  (void)sync.due(2.0, holdsNothing);
  sync.recordSent(7, digest(10, 111), digest(12, 222));
  // It merged seq 5 (no snapshot: more waited then) and never got 6 and 7 (a partition).
  sync.onReport(reportOf(2, 1, 5, digest(9, 1), digest(12, 2)), 10.0);
  EXPECT_FALSE(sync.due(11.0, holdsNothing).resend_own);
  sync.onReport(reportOf(2, 1, 5, digest(9, 1), digest(12, 2)), 12.0);
  EXPECT_FALSE(sync.due(12.5, holdsNothing).resend_own) << "within the grace period";
  sync.onReport(reportOf(2, 1, 5, digest(9, 1), digest(12, 2)), 13.5);
  EXPECT_TRUE(sync.due(13.6, holdsNothing).resend_own) << "stuck behind for the grace period";
  // A teammate that merged nothing of ours at all (no view of us) is stuck at seq 0.
  TeamSync blind(config, kSelf, 1);
  blind.heard(3, 1, 0.0);
  (void)blind.due(2.0, holdsNothing);
  blind.recordSent(4, digest(10, 111), digest(12, 222));
  PeerReport nothing;
  nothing.robot = 3;
  nothing.incarnation = 1;
  blind.onReport(nothing, 10.0);
  blind.onReport(nothing, 13.5);
  EXPECT_TRUE(blind.due(13.6, holdsNothing).resend_own);
  // Moving on (a teammate that is merely slow) is not stuck.
  TeamSync slow(config, kSelf, 1);
  slow.heard(2, 1, 0.0);
  (void)slow.due(2.0, holdsNothing);
  slow.recordSent(20, digest(10, 111), digest(12, 222));
  for (int k = 0; k < 10; ++k) slow.onReport(reportOf(2, 1, static_cast<std::uint32_t>(10 + k), digest(1, 1), digest(1, 1)), 10.0 + k);
  EXPECT_FALSE(slow.due(20.0, holdsNothing).resend_own);
}

TEST(TeamSync, ReportsAboutAnotherIncarnationAreNotJudged) {
  TeamSync sync(TeamSync::Config{}, kSelf, 2);
  sync.recordSent(1, digest(1, 1), digest(1, 1));
  PeerReport r = reportOf(2, 1, 1, digest(0, 0), digest(0, 0));  // it still reports our incarnation 1
  sync.onReport(r, 0.0);
  (void)sync.due(2.0, holdsNothing);  // the join re-send
  sync.onReport(r, 3.0);
  EXPECT_FALSE(sync.due(100.0, holdsNothing).resend_own);
}

}  // namespace
}  // namespace murmur::sharing
