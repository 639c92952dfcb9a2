// Late paths (docs/security.md, "Late paths"): with DDS-Security a robot's writer->reader path
// to a teammate opens seconds after discovery (handshake, crypto tokens, secured endpoint
// discovery; after a partition, after the re-authentication), and map deltas written before
// it would never reach that teammate. The map delta writers keep their KEEP_LAST history
// (TRANSIENT_LOCAL) and the robot's map reader asks for it: a robot whose reader matches late
// gets every delta written before, in order, then the new ones. A reader that does not ask
// (the monitor's) gets nothing old, and with dds.team.map_history off nothing old arrives
// anywhere (what the secured runs of session 4 lost).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "common/dds/typed_reader.h"
#include "robot_agent/dds/map_delta_codec.h"
#include "robot_agent/dds/robot_bus.h"
#include "robot_agent/mapping/pipeline/component_quantizer.h"
#include "tests/security/pki_fixture.h"
#include "tests/support/test_domain.h"

namespace murmur::robot_agent {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kTimeout = std::chrono::seconds(30);
constexpr std::uint32_t kEarlyDeltas = 5;  ///< written before the late robot exists
constexpr int kComponentsPerDelta = 4;

sharing::TeamDelta teamDelta(std::uint16_t sender, std::uint32_t seq) {
  sharing::TeamDelta d;
  d.sender = sender;
  d.incarnation = 1;
  d.seq = seq;
  for (int i = 0; i < kComponentsPerDelta; ++i) {
    mapping::GaussianComponent c;
    c.id = mapping::ComponentId::make(sender, 1, seq * 100 + static_cast<std::uint32_t>(i));
    c.support = 20.0F;
    c.origin_W = Eigen::Vector3f(1.0F, 2.0F, 1.0F);
    c.mean_W = Eigen::Vector3f(2.0F + 0.1F * static_cast<float>(i), 3.0F + 0.1F * static_cast<float>(seq), 1.0F);
    c.covariance = Eigen::Vector3f(0.04F, 0.01F, 0.02F).asDiagonal();
    d.added.push_back(*mapping::component_quantizer::snap(c));
  }
  return d;
}

/// Seqs of robot `sender`'s deltas drained from `bus` until `last` arrived (or the timeout).
std::vector<std::uint32_t> seqsUntil(RobotBus& bus, std::uint16_t sender, std::uint32_t last) {
  std::vector<std::uint32_t> seqs;
  const auto deadline = Clock::now() + kTimeout;
  while (Clock::now() < deadline && (seqs.empty() || seqs.back() != last)) {
    for (const DecodedDelta& d : bus.drainMapDeltas())
      if (d.delta.sender == sender) seqs.push_back(d.delta.seq);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return seqs;
}

class LatePath : public ::testing::Test {
 protected:
  void SetUp() override {
    eprosima::fastrtps::LibrarySettingsAttributes settings;
    settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
    ASSERT_TRUE(testing::runMakeCerts("--robots 2 --domain " + std::to_string(domains_.team()) + " --out '" + (tmp_.path() / "pki").string() + "'",
                                      tmp_.path() / "log"));
    config_.sim_domain = domains_.sim();
    config_.team_domain = domains_.team();
    config_.security.enabled = true;
    config_.security.certs_dir = (tmp_.path() / "pki").string();
  }

  /// Robot 1 writes kEarlyDeltas deltas alone; robot 2 and the monitor join; once robot 1's
  /// writer matched both their readers it writes one more. Returns what robot 2 received
  /// (robot 1's seqs in arrival order) and, in `monitor_seqs`, what the monitor's reader did.
  std::vector<std::uint32_t> lateJoin(std::vector<std::uint32_t>& monitor_seqs) {
    RobotBus early(config_, 1, 1);
    for (std::uint32_t seq = 1; seq <= kEarlyDeltas; ++seq) EXPECT_TRUE(early.publishMapDelta(teamDelta(1, seq)));
    // What is written must have left before anyone else exists (nothing is matched yet but our own reader).
    early.flush(2000);
    const std::uint64_t matched_before = early.mapReadersMatched();
    RobotBus late(config_, 2, 1);
    dds::DdsNode monitor_node(dds::Domain::kTeam, config_, "monitor");
    dds::TypedReader<msg::MapDeltaPubSubType> monitor(monitor_node, dds::Topic::kMapDelta, 64);
    const auto deadline = Clock::now() + kTimeout;
    while (early.mapReadersMatched() < matched_before + 2 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_GE(early.mapReadersMatched(), matched_before + 2) << "robot 1's map writer never matched robot 2's and the monitor's readers";
    EXPECT_TRUE(early.publishMapDelta(teamDelta(1, kEarlyDeltas + 1)));
    const std::vector<std::uint32_t> seqs = seqsUntil(late, 1, kEarlyDeltas + 1);
    const auto monitor_deadline = Clock::now() + kTimeout;
    while (Clock::now() < monitor_deadline && (monitor_seqs.empty() || monitor_seqs.back() != kEarlyDeltas + 1)) {
      for (auto& r : monitor.queue().drain()) monitor_seqs.push_back(r.message.seq());
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return seqs;
  }

  testing::TempDir tmp_;
  testing::TestDomains domains_;
  dds::DdsConfig config_;
};

TEST_F(LatePath, ARobotWhosePathOpensLateGetsEveryDeltaWrittenBefore) {
  std::vector<std::uint32_t> monitor_seqs;
  const std::vector<std::uint32_t> seqs = lateJoin(monitor_seqs);
  std::vector<std::uint32_t> all;
  for (std::uint32_t seq = 1; seq <= kEarlyDeltas + 1; ++seq) all.push_back(seq);
  EXPECT_EQ(seqs, all) << "robot 2 must get robot 1's early deltas from the writer's history, then the new one";
  // The monitor does not ask for history: only what was written after its reader matched.
  EXPECT_EQ(monitor_seqs, std::vector<std::uint32_t>{kEarlyDeltas + 1});
}

TEST_F(LatePath, WithoutTheHistoryTheEarlyDeltasAreLost) {
  config_.team.map_history = false;
  std::vector<std::uint32_t> monitor_seqs;
  const std::vector<std::uint32_t> seqs = lateJoin(monitor_seqs);
  EXPECT_EQ(seqs, std::vector<std::uint32_t>{kEarlyDeltas + 1}) << "volatile map deltas written before the path opened";
  EXPECT_EQ(monitor_seqs, std::vector<std::uint32_t>{kEarlyDeltas + 1});
}

}  // namespace
}  // namespace murmur::robot_agent
