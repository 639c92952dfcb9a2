// DdsNode with dds.security on (what every process uses): robot_1 and robot_2 exchange map
// deltas through TypedWriter/TypedReader in their partitions; a robot_1 with a certificate
// from another CA gets nothing and gives nothing; each refused participant is logged once,
// however often Fast DDS retries its handshake.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "common/dds/typed_reader.h"
#include "common/dds/typed_writer.h"
#include "idl/map_deltaPubSubTypes.h"
#include "tests/security/pki_fixture.h"
#include "tests/support/test_domain.h"

namespace murmur::dds {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr auto kJoinTimeout = std::chrono::seconds(20);
/// Writers keep talking this long after the team matched: Fast DDS retries refused handshakes meanwhile.
constexpr auto kSilenceWindow = std::chrono::seconds(4);

/// Lines sent to the security log sink.
struct LogCapture {
  LogCapture() {
    setSecurityLogSink([this](const std::string& line) {
      std::lock_guard<std::mutex> lock(mutex);
      lines.push_back(line);
    });
  }
  ~LogCapture() { setSecurityLogSink({}); }
  int count(const std::string& needle) {
    std::lock_guard<std::mutex> lock(mutex);
    int n = 0;
    for (const std::string& l : lines) n += l.find(needle) != std::string::npos;
    return n;
  }
  std::mutex mutex;
  std::vector<std::string> lines;
};

msg::MapDelta delta(std::uint16_t robot, std::uint32_t seq) {
  msg::MapDelta m;
  m.robot(robot);
  m.seq(seq);
  return m;
}

int countFrom(TypedReader<msg::MapDeltaPubSubType>& reader, std::uint16_t robot, std::vector<int>& seen) {
  for (auto& r : reader.queue().drain()) {
    if (r.message.robot() >= seen.size()) seen.resize(r.message.robot() + 1U, 0);
    ++seen[r.message.robot()];
  }
  return robot < seen.size() ? seen[robot] : 0;
}

TEST(SecureNode, TeamExchangesThroughPartitionsAndARogueIsRefusedAndLoggedOnce) {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  testing::TempDir tmp;
  testing::TestDomains domains;
  const std::string domain = " --domain " + std::to_string(domains.team());
  ASSERT_TRUE(testing::runMakeCerts("--robots 2" + domain + " --out '" + (tmp.path() / "team").string() + "'", tmp.path() / "log"));
  ASSERT_TRUE(testing::runMakeCerts("--robots 2" + domain + " --out '" + (tmp.path() / "rogue").string() + "'", tmp.path() / "log"));
  LogCapture log;

  DdsConfig team;
  team.sim_domain = domains.sim();
  team.team_domain = domains.team();
  team.security.enabled = true;
  team.security.certs_dir = (tmp.path() / "team").string();
  DdsConfig rogue = team;
  rogue.security.certs_dir = (tmp.path() / "rogue").string();

  DdsNode robot1(Domain::kTeam, team, "robot_1");
  DdsNode robot2(Domain::kTeam, team, "robot_2");
  DdsNode impostor(Domain::kTeam, rogue, "robot_1");  // another CA's robot_1
  ASSERT_TRUE(robot1.secured() && robot2.secured() && impostor.secured());
  TypedWriter<msg::MapDeltaPubSubType> writer1(robot1, Topic::kMapDelta);
  TypedReader<msg::MapDeltaPubSubType> reader2(robot2, Topic::kMapDelta, 4096);
  TypedWriter<msg::MapDeltaPubSubType> impostor_writer(impostor, Topic::kMapDelta);
  TypedReader<msg::MapDeltaPubSubType> impostor_reader(impostor, Topic::kMapDelta, 4096);

  const auto join_deadline = Clock::now() + kJoinTimeout;
  while (writer1.matchedReaders() == 0 && Clock::now() < join_deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(writer1.matchedReaders(), 0) << "robot_1 and robot_2 never matched through DdsNode with security on";

  std::vector<int> at_robot2;
  std::vector<int> at_impostor;
  std::uint32_t seq = 0;
  const auto end = Clock::now() + kSilenceWindow;
  while (Clock::now() < end || countFrom(reader2, 1, at_robot2) == 0) {
    ++seq;
    ASSERT_TRUE(writer1.write(delta(1, seq)));
    impostor_writer.write(delta(9, seq));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    countFrom(impostor_reader, 1, at_impostor);
    if (Clock::now() > end + kJoinTimeout) break;
  }
  EXPECT_GT(countFrom(reader2, 1, at_robot2), 0) << "robot_2 received nothing from robot_1";
  EXPECT_EQ(countFrom(reader2, 9, at_robot2), 0) << "the team accepted the impostor's data";
  EXPECT_EQ(countFrom(impostor_reader, 1, at_impostor), 0) << "the impostor read the team's data";
  EXPECT_LE(impostor_writer.matchedReaders(), 1) << "the impostor matched a team reader (its own reader is the one allowed)";

  const AuthenticationStats s1 = robot1.authenticationStats();
  const AuthenticationStats s2 = robot2.authenticationStats();
  EXPECT_GE(s1.authorized + s2.authorized, 1U);
  // Each authentication is logged once with the time it took; the writer counted its match.
  EXPECT_EQ(static_cast<std::uint64_t>(log.count("authenticated TEAM participant")),
            s1.authorized + s2.authorized + impostor.authenticationStats().authorized);
  EXPECT_GE(s1.last_authorized_s, 0.0);
  EXPECT_LT(s1.last_authorized_s, std::chrono::duration<double>(kJoinTimeout + kSilenceWindow + kJoinTimeout).count());
  EXPECT_GE(writer1.readersMatchedTotal(), 1U);
  EXPECT_GE(writer1.readersMatchedTotal(), static_cast<std::uint64_t>(writer1.matchedReaders()));
  const AuthenticationStats si = impostor.authenticationStats();
  // Which side sees the failed handshake depends on who initiates it (GUID order).
  const std::uint64_t refused = s1.refused_participants + s2.refused_participants + si.refused_participants;
  EXPECT_GE(refused, 1U) << "no refusal reported";
  // Logged once per refused participant and node, not once per handshake retry.
  EXPECT_EQ(static_cast<std::uint64_t>(log.count("refused TEAM participant")), refused);
  RecordProperty("refusal_events", std::to_string(s1.refusals + s2.refusals + si.refusals));
}

TEST(SecureNode, ASecuredTeamUnderABandwidthCapStillExchanges) {
  // The flow controller paces datagrams of max_message_size_bytes; encryption adds its
  // overhead on top, which must still fit the controller's period budget.
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  testing::TempDir tmp;
  testing::TestDomains domains;
  ASSERT_TRUE(testing::runMakeCerts("--robots 2 --domain " + std::to_string(domains.team()) + " --out '" + (tmp.path() / "pki").string() + "'",
                                    tmp.path() / "log"));
  DdsConfig team;
  team.sim_domain = domains.sim();
  team.team_domain = domains.team();
  team.team.bandwidth_bytes_per_s = 20000;
  team.security.enabled = true;
  team.security.certs_dir = (tmp.path() / "pki").string();
  DdsNode robot1(Domain::kTeam, team, "robot_1");
  DdsNode robot2(Domain::kTeam, team, "robot_2");
  TypedWriter<msg::MapDeltaPubSubType> writer(robot1, Topic::kMapDelta);
  TypedReader<msg::MapDeltaPubSubType> reader(robot2, Topic::kMapDelta, 64);
  const auto deadline = Clock::now() + kJoinTimeout;
  while (writer.matchedReaders() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(writer.matchedReaders(), 0);
  // Samples of one and of several datagrams.
  msg::MapDelta small = delta(1, 1);
  msg::MapDelta large = delta(1, 2);
  large.added().resize(300);
  ASSERT_TRUE(writer.write(small));
  ASSERT_TRUE(writer.write(large));
  std::vector<int> seen;
  while (countFrom(reader, 1, seen) < 2 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(countFrom(reader, 1, seen), 2) << "a secured, capped writer delivered nothing";
}

}  // namespace
}  // namespace murmur::dds
