#include <gtest/gtest.h>

#include "monitor/traffic/traffic_meter.h"
#include "monitor/traffic/wire_apportion.h"
#include "monitor/traffic/wire_meter.h"

namespace murmur::monitor {
namespace {

constexpr double kRateRelTol = 0.05;

ParticipantPrefix prefix(std::uint8_t b) {
  ParticipantPrefix p{};
  p.fill(b);
  return p;
}

TEST(WireMeter, SumsLocatorsAndIncarnationsPerRobot) {
  WireMeter meter(WireMeter::Config{5.0});
  meter.learnParticipant(prefix(1), 1);
  meter.learnParticipant(prefix(2), 1);  // robot 1 after a restart
  meter.learnParticipant(prefix(3), 2);
  meter.record({prefix(1), "UDPv4:127.0.0.1:7411", 10, 1000}, 1.0);
  meter.record({prefix(1), "UDPv4:127.0.0.1:7413", 5, 500}, 1.0);
  meter.record({prefix(1), "UDPv4:127.0.0.1:7411", 8, 800}, 1.5);  // older report: ignored
  meter.record({prefix(2), "UDPv4:127.0.0.1:7411", 1, 100}, 2.0);
  meter.record({prefix(3), "UDPv4:127.0.0.1:7411", 2, 200}, 2.0);
  meter.record({prefix(9), "UDPv4:127.0.0.1:7411", 7, 700}, 2.0);  // nobody's: the monitor itself, say
  auto totals = meter.perRobot(2.0);
  EXPECT_EQ(totals[1].bytes, 1600U);
  EXPECT_EQ(totals[1].packets, 16U);
  EXPECT_EQ(totals[2].bytes, 200U);
  EXPECT_EQ(meter.unattributedBytes(), 700U);
}

TEST(WireMeter, RateOverTheWindowFromCumulativeReports) {
  WireMeter meter(WireMeter::Config{5.0});
  meter.learnParticipant(prefix(1), 1);
  // 2000 B/s for 20 s, reported every 0.5 s.
  for (int i = 0; i <= 40; ++i) meter.record({prefix(1), "UDPv4:127.0.0.1:7411", static_cast<std::uint64_t>(i), 1000ULL * i}, 0.5 * i);
  const WireTotals t = meter.perRobot(20.0)[1];
  EXPECT_EQ(t.bytes, 40000U);
  EXPECT_NEAR(t.bytes_per_s, 2000.0, 2000.0 * kRateRelTol);
  // Nothing new for a whole window: the rate falls to zero, the total stays.
  const WireTotals later = meter.perRobot(30.0)[1];
  EXPECT_EQ(later.bytes, 40000U);
  EXPECT_NEAR(later.bytes_per_s, 0.0, 1e-9);
}

TEST(WireMeter, DestinationsAndTheStatisticsSamplesCost) {
  WireMeter meter(WireMeter::Config{5.0});
  meter.learnParticipant(prefix(1), 1);
  for (int i = 0; i <= 20; ++i) {
    const auto n = static_cast<std::uint64_t>(i);
    meter.record({prefix(1), "UDPv4:127.0.0.1:7410", n, 100 * n, 7410, 62}, 0.5 * i);
    meter.record({prefix(1), "UDPv4:127.0.0.1:7412", n, 1000 * n, 7412, 62}, 0.5 * i);
    meter.record({prefix(1), "UDPv4:127.0.0.1:7414", n, 1000 * n, 7414, 62}, 0.5 * i);
  }
  const WireTotals t = meter.perRobot(10.0)[1];
  EXPECT_EQ(t.bytes, 42000U);
  EXPECT_EQ(t.destinations, 3);
  EXPECT_EQ(t.statistics_samples, 63U);  // every report is one statistics sample
  EXPECT_EQ(t.statistics_bytes, 63U * 62U);
  EXPECT_NEAR(t.bytes_per_s, 4200.0, 4200.0 * kRateRelTol);
  EXPECT_NEAR(t.statistics_bytes_per_s, 6.0 * 62.0, 6.0 * 62.0 * kRateRelTol);  // 3 reports per 0.5 s
}

TEST(WireApportion, KindsByPayloadAndPerSampleOverheadTheRestIsProtocol) {
  const WireApportioner apportioner(WireApportioner::Config{56.0});
  // 100 map deltas of 400 B and 10 telemetry samples of 100 B, each sent to 2 readers.
  const std::map<std::string, KindLoad> loads = {{"map_delta", {100, 40000, 2}}, {"telemetry", {10, 1000, 2}}};
  const WireByKind w = apportioner.apportion(120000.0, loads);
  EXPECT_DOUBLE_EQ(w.kinds.at("map_delta"), 2 * (40000.0 + 100 * 56.0));
  EXPECT_DOUBLE_EQ(w.kinds.at("telemetry"), 2 * (1000.0 + 10 * 56.0));
  EXPECT_DOUBLE_EQ(w.scale, 1.0);
  EXPECT_DOUBLE_EQ(w.protocol, 120000.0 - w.kinds.at("map_delta") - w.kinds.at("telemetry"));
  // More estimated than measured: scaled down to it, nothing is invented.
  const WireByKind tight = apportioner.apportion(60000.0, loads);
  EXPECT_NEAR(tight.kinds.at("map_delta") + tight.kinds.at("telemetry"), 60000.0, 1e-6);
  EXPECT_LT(tight.scale, 1.0);
  EXPECT_NEAR(tight.protocol, 0.0, 1e-6);
}

TEST(WireApportion, AMapDeltaIsApportionedAsItsComponentsAndSupports) {
  // 100 map deltas (40000 B: 30000 B of components, 10000 B of supports), 3 copies each.
  const KindLoad map{100, 40000, 3};
  const auto [components, supports] = splitMapDeltaLoad(map, 30000.0, 10000.0);
  EXPECT_DOUBLE_EQ(components.payload_bytes, 30000.0);
  EXPECT_DOUBLE_EQ(supports.payload_bytes, 10000.0);
  EXPECT_DOUBLE_EQ(components.samples, 75.0);  // the per-sample overhead shared by payload
  EXPECT_DOUBLE_EQ(supports.samples, 25.0);
  EXPECT_DOUBLE_EQ(components.copies, 3.0);
  const WireApportioner apportioner(WireApportioner::Config{56.0});
  const WireByKind whole = apportioner.apportion(1e6, {{"map_delta", map}});
  const WireByKind split = apportioner.apportion(1e6, {{kComponentsKind, components}, {kSupportsKind, supports}});
  EXPECT_DOUBLE_EQ(kindBytes(split, kComponentsKind), 3 * (30000.0 + 75 * 56.0));
  EXPECT_DOUBLE_EQ(kindBytes(split, kSupportsKind), 3 * (10000.0 + 25 * 56.0));
  EXPECT_DOUBLE_EQ(kindBytes(split, "map_delta"), whole.kinds.at("map_delta"));  // the parts add up to the whole
  EXPECT_DOUBLE_EQ(kindBytes(whole, "map_delta"), whole.kinds.at("map_delta"));
  EXPECT_DOUBLE_EQ(split.protocol, whole.protocol);
  EXPECT_DOUBLE_EQ(kindBytes(split, "protocol"), split.protocol);
  EXPECT_DOUBLE_EQ(kindBytes(split, "telemetry"), 0.0);
  // No payload in either part (cannot happen for a real delta): all of it stays components.
  const auto [only, none] = splitMapDeltaLoad(KindLoad{4, 0, 1}, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(only.samples, 4.0);
  EXPECT_DOUBLE_EQ(none.samples, 0.0);
}

TEST(TrafficMeter, TableTotalCountsAMapDeltaOnce) {
  TrafficMeter meter(TrafficMeter::Config{});
  meter.record(1, "map_delta", 5000, 1.0);
  meter.record(1, kComponentsKind, 4000, 1.0);
  meter.record(1, kSupportsKind, 1000, 1.0);
  meter.record(1, "telemetry", 500, 1.0);
  const std::string table = formatTrafficTable(meter.rows(1.0), 1.0);
  const std::string total = table.substr(table.rfind("total"));
  EXPECT_NE(total.find(" 5.5\n"), std::string::npos) << table;  // 5500 B: the MapDelta once, not 10500 B
  EXPECT_NE(table.find("supports"), std::string::npos) << table;
  EXPECT_TRUE(isMapDeltaPart(kSupportsKind));
  EXPECT_FALSE(isMapDeltaPart("map_delta"));
}

}  // namespace
}  // namespace murmur::monitor
