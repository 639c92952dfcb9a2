#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <cstdlib>
#include <thread>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "common/dds/dds_node.h"
#include "common/dds/typed_writer.h"
#include "idl/view_deltaPubSubTypes.h"
#include "monitor/dds/monitor_bus.h"
#include "monitor/dds/rtps_sent_reader.h"
#include "monitor/traffic/wire_meter.h"
#include "tests/support/test_domain.h"

namespace murmur::monitor {
namespace {

constexpr int kSamples = 40;
constexpr int kViewsPerSample = 20;  // 20 views of 28 B: ~600 B payload per sample
// Least RTPS cost of one sample in its own datagram: the 20 B RTPS header and the 24 B DATA
// submessage header (RTPS 2.3, 8.3.3 and 8.3.7.2); timestamps, inline QoS and heartbeats add more.
constexpr std::uint64_t kMinOverheadPerSampleBytes = 44;

msg::ViewDelta makeDelta(std::uint32_t seq) {
  msg::ViewDelta d;
  d.robot(1);
  d.incarnation(1);
  d.seq(seq);
  for (int i = 0; i < kViewsPerSample; ++i) {
    msg::View v;
    v.id((1ULL << 48) | (1ULL << 32) | (seq * 100U + static_cast<std::uint32_t>(i)));
    v.x_m(static_cast<float>(i));
    v.y_m(static_cast<float>(seq));
    v.z_m(1.5F);
    v.gain_bits(10.0F);
    d.upsert().push_back(v);
  }
  return d;
}

TEST(WireStatistics, AStatisticsSampleIsSixtyTwoBytesOfCdr) {
  // The monitor counts what the statistics themselves cost on the wire with this size.
  RtpsSentType type;
  RtpsSentSample sample;
  sample.packet_count = 12345;
  sample.byte_count = 6789012;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(256);
  ASSERT_TRUE(type.serialize(&sample, &payload));
  EXPECT_EQ(payload.length, kRtpsSentPayloadBytes);
}

TEST(WireStatistics, RtpsSentBytesExceedThePayloadByTheHeaders) {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;  // through the transport, as between processes
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  testing::TestDomains domains;
  dds::DdsConfig config;
  config.sim_domain = domains.sim();
  config.team_domain = domains.team();

  // The robot's TEAM participant publishes RTPS_SENT statistics, as robot_agent's will.
  ::setenv("FASTDDS_STATISTICS", "RTPS_SENT_TOPIC", 1);
  auto robot = std::make_unique<dds::DdsNode>(dds::Domain::kTeam, config, "robot_1");
  ::unsetenv("FASTDDS_STATISTICS");
  MonitorBus bus(config, 0, 16, true);
  dds::TypedWriter<msg::ViewDeltaPubSubType> writer(*robot, dds::Topic::kViewDelta);
  const auto match_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while ((writer.matchedReaders() == 0 || bus.wireWritersMatched() == 0) && std::chrono::steady_clock::now() < match_deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(writer.matchedReaders(), 0) << "the monitor never matched the writer";
  ASSERT_GT(bus.wireWritersMatched(), 0) << "no RTPS_SENT statistics writer matched: is Fast DDS built without statistics?";

  std::uint64_t payload_sent = 0;
  for (int i = 1; i <= kSamples; ++i) {
    ASSERT_TRUE(writer.write(makeDelta(static_cast<std::uint32_t>(i))));
    payload_sent += writer.serializedSize(makeDelta(static_cast<std::uint32_t>(i)));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  WireMeter wire;
  std::map<std::string, std::uint32_t> locators;
  std::uint64_t samples = 0, payload = 0, views = 0;
  auto robot_wire = [&] { return wire.perRobot(0.0)[1]; };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    for (const TeamSample& s : bus.drainTeam()) {
      ++samples;
      payload += s.bytes;
      wire.learnParticipant(s.participant, s.robot);
    }
    for (const ViewChanges& c : bus.drainViewChanges()) views += c.upsert.size();
    for (const WireSample& w : bus.drainWire()) {
      wire.record(w, 0.0);
      locators[w.locator] = w.port;
    }
    if (samples == kSamples && robot_wire().bytes >= payload + kSamples * kMinOverheadPerSampleBytes) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (const auto& [locator, port] : locators) std::printf("RTPS_SENT destination %s (port %u)\n", locator.c_str(), port);
  // Payload: exact.
  EXPECT_EQ(samples, static_cast<std::uint64_t>(kSamples));
  EXPECT_EQ(payload, payload_sent);
  EXPECT_EQ(views, static_cast<std::uint64_t>(kSamples * kViewsPerSample));
  // Wire: every sample's bytes plus at least its RTPS headers, in at least one datagram each.
  const WireTotals w = robot_wire();
  EXPECT_GE(w.packets, static_cast<std::uint64_t>(kSamples));
  EXPECT_GE(w.bytes, payload + kSamples * kMinOverheadPerSampleBytes) << "wire " << w.bytes << " B, payload " << payload << " B";
  std::printf("payload %llu B in %llu samples; RTPS sent by the robot's participant %llu B in %llu datagrams (%.1f B/sample over payload)\n",
              static_cast<unsigned long long>(payload), static_cast<unsigned long long>(samples),
              static_cast<unsigned long long>(w.bytes), static_cast<unsigned long long>(w.packets),
              static_cast<double>(w.bytes - payload) / kSamples);
}

}  // namespace
}  // namespace murmur::monitor
