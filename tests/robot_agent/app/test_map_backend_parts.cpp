// The robot loop's small parts beside the map backends: the teammates' digest reports the drain
// compares with (PeerDigests), and the state and log lines a replan's outcome gives (PlanReport).

#include <gtest/gtest.h>

#include <memory>
#include <sstream>
#include <string>

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include "robot_agent/app/peer_digests.h"
#include "robot_agent/app/plan_report.h"

namespace murmur::robot_agent {
namespace {

sharing::PeerReport report(std::uint16_t robot, std::uint64_t count, std::uint64_t digest, bool stopping = true) {
  sharing::PeerReport r;
  r.robot = robot;
  r.store_count = count;
  r.store_digest = digest;
  r.stopping = stopping;
  return r;
}

TEST(PeerDigests, ATeammateNotHeardDrainingNeverAgrees) {
  PeerDigests peers(1, 3);
  EXPECT_FALSE(peers.agree(5, 42));  // nobody heard
  peers.record(report(2, 5, 42));
  EXPECT_FALSE(peers.agree(5, 42));  // robot 3 silent: lost reports, or dead (the timeout bounds the wait)
  peers.record(report(3, 5, 42, false));
  EXPECT_FALSE(peers.agree(5, 42));  // robot 3 still exploring: its map may still grow
  peers.record(report(3, 5, 42));
  EXPECT_TRUE(peers.agree(5, 42));
}

TEST(PeerDigests, EveryTeammatesLatestDrainReportMustCarryTheSameCountAndDigest) {
  PeerDigests peers(2, 3);
  peers.record(report(1, 5, 42));
  peers.record(report(3, 5, 42));
  EXPECT_TRUE(peers.agree(5, 42));
  EXPECT_FALSE(peers.agree(5, 43));  // same count, other digest
  EXPECT_FALSE(peers.agree(6, 42));  // same digest value, other count
  peers.record(report(3, 6, 41));    // robot 3's newer report replaces its older one
  EXPECT_FALSE(peers.agree(5, 42));
  EXPECT_FALSE(peers.agree(6, 41));  // robot 1 still reports (5, 42)
  peers.record(report(1, 6, 41));
  EXPECT_TRUE(peers.agree(6, 41));
}

TEST(PeerDigests, ItsOwnReportAndAlienRobotsDoNotCount) {
  PeerDigests peers(1, 2);
  peers.record(report(1, 9, 9));  // its own telemetry, heard back
  peers.record(report(7, 9, 9));  // not of this team
  EXPECT_FALSE(peers.agree(9, 9));
  peers.record(report(2, 9, 9));
  EXPECT_TRUE(peers.agree(9, 9));
  EXPECT_TRUE(PeerDigests(1, 1).agree(3, 4));  // a team of one agrees with itself
}

class PlanReportTest : public ::testing::Test {
 protected:
  PlanReportTest()
      : log_(std::make_shared<spdlog::logger>("plan_report", std::make_shared<spdlog::sinks::ostream_sink_mt>(out_))),
        report_(20.0, 30.0, log_),
        contacts_(planning::ContactMap::Config{}) {
    log_->set_level(spdlog::level::info);
    log_->set_pattern("%v");
  }
  /// The log lines written since the last call.
  std::string lines() {
    log_->flush();
    std::string s = out_.str();
    out_.str("");
    return s;
  }
  static ReplanOutcome outcome(planning::PlannerStatus status) {
    ReplanOutcome o;
    o.status = status;
    return o;
  }
  msg::RobotState on(const ReplanOutcome& o, msg::RobotState state) {
    return report_.onOutcome(o, state, Eigen::Vector3d(1.0, 2.0, 3.0), 12.5, contacts_);
  }

  std::ostringstream out_;
  std::shared_ptr<spdlog::logger> log_;
  PlanReport report_;
  planning::ContactMap contacts_;
};

TEST_F(PlanReportTest, ACommandMeansExploring) {
  ReplanOutcome o = outcome(planning::PlannerStatus::kPlanned);
  o.command = motion::PolyTrajectory();
  EXPECT_EQ(on(o, msg::STATE_STARTING), msg::STATE_EXPLORING);
  EXPECT_EQ(on(o, msg::STATE_DONE), msg::STATE_EXPLORING);  // a done robot that plans again explores again
  EXPECT_EQ(lines(), "");
}

TEST_F(PlanReportTest, NothingToGainIsDoneAndSaidOnce) {
  const ReplanOutcome o = outcome(planning::PlannerStatus::kNothingToGain);
  EXPECT_EQ(on(o, msg::STATE_EXPLORING), msg::STATE_DONE);
  EXPECT_NE(lines().find("nothing left worth exploring within reach at t = 12.5 s"), std::string::npos);
  EXPECT_EQ(on(o, msg::STATE_DONE), msg::STATE_DONE);
  EXPECT_EQ(lines(), "");
}

TEST_F(PlanReportTest, StuckAndPinnedGiveUp) {
  ReplanOutcome stuck = outcome(planning::PlannerStatus::kNoSafePlan);
  stuck.stuck = true;
  EXPECT_EQ(on(stuck, msg::STATE_EXPLORING), msg::STATE_DONE);
  EXPECT_NE(lines().find("no safe plan for 30 s at (1.00, 2.00, 3.00), last: "), std::string::npos);
  ReplanOutcome pinned = outcome(planning::PlannerStatus::kNoSafePlan);
  pinned.pinned = true;
  EXPECT_EQ(on(pinned, msg::STATE_EXPLORING), msg::STATE_DONE);
  EXPECT_NE(lines().find("cannot get free: reporting done"), std::string::npos);
}

TEST_F(PlanReportTest, AFailedOrPendingReplanKeepsTheState) {
  EXPECT_EQ(on(outcome(planning::PlannerStatus::kNoPlanInBudget), msg::STATE_EXPLORING), msg::STATE_EXPLORING);
  ReplanOutcome pending = outcome(planning::PlannerStatus::kPlanned);
  pending.pending = true;
  EXPECT_EQ(on(pending, msg::STATE_STARTING), msg::STATE_STARTING);
}

TEST_F(PlanReportTest, TheStallWarningOncePerBall) {
  ReplanOutcome left = outcome(planning::PlannerStatus::kPlanned);
  left.command = motion::PolyTrajectory();
  left.left = planning::LeaveRegion{Eigen::Vector3d(4.0, 5.0, 1.0), 0.5};
  on(left, msg::STATE_EXPLORING);
  EXPECT_NE(lines().find("its plans kept it within 0.50 m of (4.00, 5.00, 1.00) for 20 s"), std::string::npos);
  on(left, msg::STATE_EXPLORING);
  EXPECT_EQ(lines(), "");  // the same stall: said already
  ReplanOutcome pending = outcome(planning::PlannerStatus::kPlanned);
  pending.pending = true;
  on(pending, msg::STATE_EXPLORING);  // a pending replan does not end the stall
  on(left, msg::STATE_EXPLORING);
  EXPECT_EQ(lines(), "");
  ReplanOutcome free = outcome(planning::PlannerStatus::kPlanned);
  free.command = motion::PolyTrajectory();
  on(free, msg::STATE_EXPLORING);  // left the ball
  on(left, msg::STATE_EXPLORING);
  EXPECT_NE(lines().find("its plans kept it within"), std::string::npos);
}

}  // namespace
}  // namespace murmur::robot_agent
