// What secured namespace runs need from the catch-up exchange (docs/security.md, "Secured
// namespace runs under loss and partition"). With DDS-Security a robot's writer->reader path
// to a teammate opens 1-2 s after the simulation starts under 10 % loss, and not at the same
// time as the teammate's path back: the first delta and the join re-send (timed from hearing
// the teammate) can both be written before our path exists and never arrive. The teammate's
// reports then hold no view of us at all, and TeamSync ignores such reports, so nothing is
// re-sent again. The first case below is the behaviour the fix must give: it failed on the
// TeamSync of 639fadc and passes since TeamSync re-sends to a teammate that holds no view of us.
#include <gtest/gtest.h>

#include "robot_agent/sharing/team_sync.h"

namespace murmur::sharing {
namespace {

constexpr std::uint16_t kSelf = 2;
constexpr std::uint16_t kTeammate = 1;
constexpr double kReportPeriodS = 1.0;  ///< telemetry period of the namespace scenarios
constexpr double kHorizonS = 15.0;      ///< well past join delay + grace + first back-off

/// Robot 1's report that it holds only its own data (nothing of robot 2).
PeerReport reportWithoutUs() {
  PeerReport r;
  r.robot = kTeammate;
  r.incarnation = 1;
  OwnerView own;
  own.robot = kTeammate;
  own.incarnation = 1;
  own.last_seq = 3;
  r.views.push_back(own);
  return r;
}

TEST(SecuredCatchUp, ATeammateThatNeverGotOurDeltasGetsAnotherResend) {
  const TeamSync::Config config;
  TeamSync sync(config, kSelf, 1);
  sync.recordSent(1, StoreDigest::fromParts(120, 0x1234), StoreDigest::fromParts(120, 0x5678));
  const auto holds = [](std::uint16_t) { return false; };
  // Robot 1 is heard (its path to us is open); the join re-send follows after join_delay_s and
  // is lost: our path to it is not open yet.
  sync.onReport(reportWithoutUs(), 0.0);
  ASSERT_TRUE(sync.due(config.join_delay_s, holds).resend_own);
  // Its reports keep saying it holds nothing of ours: another re-send must follow.
  int resends = 0;
  for (double t = kReportPeriodS; t <= kHorizonS; t += kReportPeriodS) {
    sync.onReport(reportWithoutUs(), t);
    resends += sync.due(t + 0.01, holds).resend_own ? 1 : 0;
  }
  EXPECT_GE(resends, 1) << "a teammate whose reports hold nothing of this robot never gets another re-send";
}

TEST(SecuredCatchUp, TheJoinResendIsTimedFromHearingTheTeammate) {
  // The current rule, which the secured runs defeat when our path opens after hearing it.
  const TeamSync::Config config;
  TeamSync sync(config, kSelf, 1);
  const auto holds = [](std::uint16_t) { return false; };
  sync.onReport(reportWithoutUs(), 5.0);
  EXPECT_FALSE(sync.due(5.0 + 0.5 * config.join_delay_s, holds).resend_own);
  EXPECT_TRUE(sync.due(5.0 + config.join_delay_s, holds).resend_own);
}

}  // namespace
}  // namespace murmur::sharing
