#include <gtest/gtest.h>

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

}  // namespace
}  // namespace murmur::monitor
