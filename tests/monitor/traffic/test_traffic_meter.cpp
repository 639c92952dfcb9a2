#include <gtest/gtest.h>

#include "monitor/traffic/traffic_meter.h"

namespace murmur::monitor {
namespace {

TEST(TrafficMeter, CountsExactlyAndRatesOverTheWindow) {
  TrafficMeter meter(TrafficMeter::Config{5.0});
  // Robot 1 sends 100 B at 10 Hz for 20 s; robot 2 sends 1000 B at 1 Hz.
  for (int i = 0; i < 200; ++i) meter.record(1, "map_delta", 100, 0.1 * i);
  for (int i = 0; i < 20; ++i) meter.record(2, "telemetry", 1000, 1.0 * i);
  const auto rows = meter.rows(19.95);
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[0].totals.samples, 200U);
  EXPECT_EQ(rows[0].totals.bytes, 20000U);
  EXPECT_NEAR(rows[0].rates.bytes_per_s, 1000.0, 1000.0 * 0.03);
  EXPECT_NEAR(rows[0].rates.samples_per_s, 10.0, 0.3);
  EXPECT_NEAR(rows[1].rates.bytes_per_s, 1000.0, 1000.0 * 0.21);  // 5 or 6 samples in a 5 s window
  const auto sums = meter.totalsByTopic(19.95);
  ASSERT_EQ(sums.size(), 2U);
  EXPECT_EQ(meter.totals(2, "telemetry").bytes, 20000U);
}

TEST(TrafficMeter, RatesFallToZeroWhenAStreamStops) {
  TrafficMeter meter(TrafficMeter::Config{2.0});
  meter.record(1, "map_delta", 500, 1.0);
  EXPECT_GT(meter.rows(1.5)[0].rates.bytes_per_s, 0.0);
  EXPECT_EQ(meter.rows(10.0)[0].rates.bytes_per_s, 0.0);
  EXPECT_EQ(meter.rows(10.0)[0].totals.bytes, 500U);
}

TEST(TrafficMeter, TableHasOneLinePerStreamAndATotal) {
  TrafficMeter meter(TrafficMeter::Config{5.0});
  meter.record(1, "telemetry", 200, 0.0);
  meter.record(2, "telemetry", 200, 0.0);
  const std::string table = formatTrafficTable(meter.rows(1.0), 1.0);
  EXPECT_NE(table.find("total"), std::string::npos);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 4);
}

}  // namespace
}  // namespace murmur::monitor
