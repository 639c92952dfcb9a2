#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "common/dds/typed_writer.h"
#include "robot_agent/app/mapping_node.h"
#include "robot_agent/dds/map_delta_codec.h"
#include "robot_agent/dds/robot_bus.h"
#include "robot_agent/mapping/pipeline/component_quantizer.h"
#include "tests/support/test_domain.h"

namespace murmur::robot_agent {
namespace {

using sharing::RejectReason;

constexpr int kTeam = 3;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// Valid components of (robot, incarnation), at wire precision.
std::vector<mapping::GaussianComponent> components(std::uint16_t robot, int n, std::uint32_t first = 1) {
  std::vector<mapping::GaussianComponent> out;
  for (int i = 0; i < n; ++i) {
    mapping::GaussianComponent c;
    c.id = mapping::ComponentId::make(robot, 1, first + static_cast<std::uint32_t>(i));
    c.support = 50.0F;
    c.origin_W = Eigen::Vector3f(1.0F, 2.0F, 1.0F);
    c.mean_W = Eigen::Vector3f(2.0F + 0.1F * static_cast<float>(i), 3.0F, 1.0F);
    c.covariance = Eigen::Vector3f(0.04F, 0.01F, 0.02F).asDiagonal();
    out.push_back(*mapping::component_quantizer::snap(c));
  }
  return out;
}

msg::MapDelta encoded(std::uint16_t sender, std::uint32_t seq, const std::vector<mapping::GaussianComponent>& added,
                      std::vector<sharing::SupportChange> supports = {}) {
  sharing::TeamDelta d;
  d.sender = sender;
  d.incarnation = 1;
  d.seq = seq;
  d.added = added;
  d.supports = std::move(supports);
  return *MapDeltaCodec::encode(d);
}

TEST(MaliciousTeammate, EveryBadMessageIsRejectedCountedAndLeavesTheMapAlone) {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;  // through the transport, as between robots
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  testing::TestDomains domains;
  dds::DdsConfig config;
  config.sim_domain = domains.sim();
  config.team_domain = domains.team();
  RobotBus victim_bus(config, 1, 1);
  sharing::TeamMapMerger::Config merge;
  merge.max_components_per_delta = 100;  // so that an oversized delta is cheap to build
  MappingNode victim(mapping::FrameMapper::Config{}, merge, sharing::MapOutbox::Config{}, sharing::TeamSync::Config{}, 0.0, 1,
                     1, kTeam, {});

  // An authenticated participant on the TEAM domain that publishes whatever it likes.
  dds::DdsNode attacker(dds::Domain::kTeam, config, "attacker");
  dds::TypedWriter<msg::MapDeltaPubSubType> writer(attacker, dds::Topic::kMapDelta);
  const auto match_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (writer.matchedReaders() == 0 && std::chrono::steady_clock::now() < match_deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(writer.matchedReaders(), 0);

  std::vector<msg::MapDelta> bad;
  {  // NaN in a sensor origin
    msg::MapDelta m = encoded(2, 2, components(2, 3, 100));
    m.origins()[0].x(kNaN);
    bad.push_back(m);
  }
  {  // a singular covariance factor (zero diagonal: not positive definite)
    msg::MapDelta m = encoded(2, 3, components(2, 1, 200));
    m.added()[0].chol_f16()[0] = 0;
    bad.push_back(m);
  }
  {  // NaN support
    msg::MapDelta m = encoded(2, 4, components(2, 1, 300));
    m.added()[0].support(kNaN);
    bad.push_back(m);
  }
  {  // an origin index out of range
    msg::MapDelta m = encoded(2, 5, components(2, 1, 400));
    m.added()[0].origin(7);
    bad.push_back(m);
  }
  bad.push_back(encoded(2, 6, components(2, 101, 500)));                           // more than the bound
  bad.push_back(encoded(9, 1, components(9, 2)));                                  // not a team member
  {  // robot 2 handing robot 1 (a first incarnation) components with robot 1's ids
    msg::MapDelta m = encoded(2, 7, components(2, 2, 700));
    m.owner_robot(1);
    m.owner_incarnation(1);
    bad.push_back(m);
  }
  {  // robot 2 forging robot 1's support contributions
    msg::MapDelta m = encoded(2, 8, {}, {{mapping::ComponentId::make(2, 1, 1), 99.0F}});
    m.contributor(1);
    bad.push_back(m);
  }
  {  // "returns" to robot 3: not for robot 1 (robot 3 judges them), skipped without effect
    msg::MapDelta m = encoded(2, 11, components(2, 2, 800), {{mapping::ComponentId::make(2, 1, 1), 99.0F}});
    m.owner_robot(3);
    m.contributor(3);
    bad.push_back(m);
  }
  bad.push_back(encoded(2, 9, {}, {{mapping::ComponentId::make(2, 1, 1), -5.0F}}));  // negative support
  bad.push_back(encoded(2, 10, {}, {{mapping::ComponentId::make(7, 1, 1), 5.0F}}));  // a robot outside the team

  // One good delta first, then every bad one, then the good one again (a duplicate).
  const msg::MapDelta good = encoded(2, 1, components(2, 5));
  ASSERT_TRUE(writer.write(good));
  for (const msg::MapDelta& m : bad) ASSERT_TRUE(writer.write(m));
  ASSERT_TRUE(writer.write(good));

  std::size_t received = 0;
  std::pair<std::uint64_t, std::uint64_t> after_good{};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (received < bad.size() + 2 && std::chrono::steady_clock::now() < deadline) {
    for (const DecodedDelta& d : victim_bus.drainMapDeltas()) {
      victim.onRemote(d.delta, d.undecodable, 0.0);
      if (++received == 1) after_good = victim.digest();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(received, bad.size() + 2) << "not every message arrived";
  EXPECT_EQ(after_good.first, 5U);
  EXPECT_EQ(victim.digest(), after_good) << "a bad message changed the map";
  EXPECT_EQ(victim.digest(), victim.scanDigest());

  const auto& by_sender = victim.rejectsBySender();
  ASSERT_EQ(by_sender.count(2), 1U);
  const RejectCounts& r2 = by_sender.at(2);
  EXPECT_EQ(r2[static_cast<int>(RejectReason::kBadSupport)], 1U) << "the negative support";
  EXPECT_EQ(r2[static_cast<int>(RejectReason::kTooLarge)], 1U);
  EXPECT_EQ(r2[static_cast<int>(RejectReason::kForeignId)], 2U + 1U + 1U) << "two handed, one forged, one outside";
  ASSERT_EQ(by_sender.count(9), 1U);
  EXPECT_EQ(by_sender.at(9)[static_cast<int>(RejectReason::kUnknownSender)], 1U);
  // Components the codec could not decode: three behind the NaN origin, the singular one, the
  // NaN support and the bad origin index.
  EXPECT_EQ(victim.totals().undecodable, 3U + 1U + 1U + 1U);
  EXPECT_EQ(victim.totals().rejected, 6U + 1U + 1U + 4U + 1U);
}

}  // namespace
}  // namespace murmur::robot_agent
