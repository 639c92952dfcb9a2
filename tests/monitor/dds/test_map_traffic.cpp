// The monitor's per-kind traffic of overheard MapDeltas: a test writer publishes deltas with
// known numbers of components and support updates; the counts the monitor keeps for
// "components" and "supports" equal the CDR sizes of those parts byte for byte.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "common/dds/dds_node.h"
#include "common/dds/typed_writer.h"
#include "idl/map_deltaPubSubTypes.h"
#include "monitor/dds/monitor_bus.h"
#include "monitor/traffic/traffic_meter.h"
#include "tests/monitor/dds/map_delta_samples.h"
#include "tests/support/test_domain.h"

namespace murmur::monitor {
namespace {

constexpr int kRounds = 6;
constexpr double kSamplePeriodS = 0.1;  // stamped as if one delta per 0.1 simulated s
constexpr double kRateRelTol = 1e-9;    // the window holds every sample: rates are exact

TEST(MapTraffic, ComponentsAndSupportsPayloadExactPerKind) {
  murmur::testing::TestDomains domains;
  dds::DdsConfig config;
  config.sim_domain = domains.sim();
  config.team_domain = domains.team();
  dds::DdsNode robot(dds::Domain::kTeam, config, "robot_3");
  MonitorBus bus(config, 0, 16, false);
  dds::TypedWriter<msg::MapDeltaPubSubType> writer(robot, dds::Topic::kMapDelta);
  const auto match_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (writer.matchedReaders() == 0 && std::chrono::steady_clock::now() < match_deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(writer.matchedReaders(), 0) << "the monitor never matched the writer";

  // Components only, mixed, supports only, and an empty delta (counted as supports).
  const std::vector<testing::DeltaShape> shapes = {{1, 12, {}}, {2, 30, {40, 5}}, {0, 0, {25}}, {0, 0, {}}, {1, 1, {1}}};
  std::uint64_t want_total = 0, want_components = 0, want_supports = 0, sent_bytes = 0;
  std::uint64_t want_component_samples = 0, want_support_samples = 0;
  std::uint32_t seq = 0;
  for (int round = 0; round < kRounds; ++round) {
    for (const testing::DeltaShape& shape : shapes) {
      const msg::MapDelta d = testing::makeMapDelta(3, ++seq, shape);
      ASSERT_TRUE(writer.write(d));
      sent_bytes += writer.serializedSize(d);
      const testing::ExpectedBytes want = testing::expectedBytes(shape);
      want_total += want.total;
      want_components += want.components;
      want_supports += want.supports;
      want_component_samples += want.components > 0;
      want_support_samples += want.supports > 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const std::uint64_t sent = static_cast<std::uint64_t>(kRounds) * shapes.size();

  TrafficMeter meter(TrafficMeter::Config{1000.0});
  std::uint64_t received = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (received < sent && std::chrono::steady_clock::now() < deadline) {
    for (const TeamSample& s : bus.drainTeam()) {
      EXPECT_EQ(s.map.total, s.bytes) << "the split's total is not the reader's serialized size";
      const double now_s = kSamplePeriodS * static_cast<double>(received++);
      for (const auto& [kind, bytes] : trafficKindsOf(s)) meter.record(s.robot, kind, bytes, now_s);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(received, sent);
  const StreamTotals map = meter.totals(3, "map_delta");
  const StreamTotals components = meter.totals(3, kComponentsKind);
  const StreamTotals supports = meter.totals(3, kSupportsKind);
  EXPECT_EQ(map.samples, sent);
  EXPECT_EQ(map.bytes, want_total);
  EXPECT_EQ(map.bytes, sent_bytes);
  EXPECT_EQ(components.bytes, want_components);
  EXPECT_EQ(supports.bytes, want_supports);
  EXPECT_EQ(components.bytes + supports.bytes, map.bytes);
  EXPECT_EQ(components.samples, want_component_samples);
  EXPECT_EQ(supports.samples, want_support_samples);
  // Rates over a window that holds the whole stream: the parts add up to the whole.
  const double now_s = kSamplePeriodS * static_cast<double>(sent);
  double map_rate = 0.0, parts_rate = 0.0;
  for (const TrafficRow& r : meter.rows(now_s)) (isMapDeltaPart(r.topic) ? parts_rate : map_rate) += r.rates.bytes_per_s;
  EXPECT_NEAR(parts_rate, map_rate, map_rate * kRateRelTol);
  EXPECT_NEAR(map_rate, static_cast<double>(want_total) / 1000.0, map_rate * kRateRelTol);
}

}  // namespace
}  // namespace murmur::monitor
