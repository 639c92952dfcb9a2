#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "monitor/evaluation/exploration_metrics.h"

namespace murmur::monitor {
namespace {

constexpr double kTimeTolS = 1e-9;
constexpr double kInitialBits = 5000.0;

/// Reduction 50 bits/s sampled every 3 s up to 30 s (final 1500 bits): linear, so interpolation is exact.
ExplorationMetrics linearSeries(const ExplorationMetrics::Config& config = ExplorationMetrics::Config{}) {
  ExplorationMetrics m(config);
  for (int k = 0; k <= 10; ++k) {
    const double t = 3.0 * k;
    m.add(t, kInitialBits - 50.0 * t, 50.0 * t);
  }
  return m;
}

TEST(ExplorationMetrics, TimeToLevelsOfALinearSeriesIsAnalytic) {
  const ExplorationMetrics m = linearSeries();
  EXPECT_DOUBLE_EQ(m.referenceReductionBits(), 1500.0);
  for (const double level : {0.1, 0.3, 0.6, 0.9, 0.25, 1.0}) {
    const auto t = m.timeToFraction(level);
    ASSERT_TRUE(t) << level;
    EXPECT_NEAR(*t, level * 1500.0 / 50.0, kTimeTolS) << level;  // r(t) = 50 t
  }
}

TEST(ExplorationMetrics, InterpolatesBetweenTheSamplesAroundTheCrossing) {
  // Quadratic r(t) = 1000 (t / 20)^2 sampled every 2 s: the oracle is the chord through the bracket.
  ExplorationMetrics m;
  std::vector<double> ts, rs;
  for (int k = 0; k <= 10; ++k) {
    const double t = 2.0 * k;
    ts.push_back(t);
    rs.push_back(1000.0 * (t / 20.0) * (t / 20.0));
    m.add(t, kInitialBits - rs.back(), rs.back());
  }
  for (const double level : {0.1, 0.3, 0.6, 0.9}) {
    const double target = level * 1000.0;
    std::size_t i = 1;
    while (rs[i] < target) ++i;
    const double expected = ts[i - 1] + (target - rs[i - 1]) / (rs[i] - rs[i - 1]) * (ts[i] - ts[i - 1]);
    ASSERT_TRUE(m.timeToFraction(level));
    EXPECT_NEAR(*m.timeToFraction(level), expected, kTimeTolS) << level;
  }
  // 10 %: 100 bits lies between t = 6 (90 bits) and t = 8 (160 bits).
  EXPECT_NEAR(*m.timeToFraction(0.1), 6.0 + 10.0 / 70.0 * 2.0, kTimeTolS);
}

TEST(ExplorationMetrics, ConfiguredReferenceAndUnreachedLevels) {
  ExplorationMetrics::Config c;
  c.reference_reduction_bits = 3000.0;
  const ExplorationMetrics m = linearSeries(c);
  EXPECT_DOUBLE_EQ(m.fraction(1500.0), 0.5);
  EXPECT_NEAR(*m.timeToFraction(0.3), 18.0, kTimeTolS);
  EXPECT_FALSE(m.timeToFraction(0.6));
  const ExplorationSummary s = m.summary();
  EXPECT_DOUBLE_EQ(s.final_fraction, 0.5);
  ASSERT_EQ(s.time_to_level.size(), 4u);
  EXPECT_FALSE(s.time_to_level[3].time_s);
  const nlohmann::json j = s;
  EXPECT_TRUE(j["time_to_level"][3]["time_s"].is_null());
  EXPECT_DOUBLE_EQ(j["time_to_level"][1]["time_s"].get<double>(), 18.0);
  EXPECT_DOUBLE_EQ(j["reference_reduction_bits"].get<double>(), 3000.0);
}

TEST(ExplorationMetrics, SummaryJson) {
  const nlohmann::json j = linearSeries().summary();
  EXPECT_EQ(j["samples"].get<int>(), 11);
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(j["initial_entropy_bits"].get<double>(), kInitialBits);
  EXPECT_DOUBLE_EQ(j["final_entropy_bits"].get<double>(), kInitialBits - 1500.0);
  EXPECT_DOUBLE_EQ(j["final_reduction_bits"].get<double>(), 1500.0);
  EXPECT_DOUBLE_EQ(j["final_fraction"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["time_to_level"][0]["level"].get<double>(), 0.1);
  EXPECT_NEAR(j["time_to_level"][2]["time_s"].get<double>(), 18.0, kTimeTolS);
}

TEST(ExplorationMetrics, CsvHasTheHeaderAndOneRowPerSample) {
  const std::string csv = linearSeries().csv();
  std::istringstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "sim_s,entropy_bits,entropy_reduction_bits,fraction");
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 11u);
  EXPECT_EQ(rows[0], "0.000,5000.000,0.000,0.000000");
  EXPECT_EQ(rows[4], "12.000,4400.000,600.000,0.400000");
  EXPECT_EQ(rows[10], "30.000,3500.000,1500.000,1.000000");
}

TEST(ExplorationMetrics, EmptySeriesAndTimeGoingBackwards) {
  ExplorationMetrics m;
  EXPECT_DOUBLE_EQ(m.referenceReductionBits(), 0.0);
  EXPECT_FALSE(m.timeToFraction(0.1));
  EXPECT_EQ(m.csv(), "sim_s,entropy_bits,entropy_reduction_bits,fraction\n");
  EXPECT_TRUE(m.add(5.0, 10.0, 0.0));
  EXPECT_FALSE(m.add(4.0, 9.0, 1.0));
  EXPECT_EQ(m.samples().size(), 1u);
  EXPECT_EQ(m.summary().samples, 1u);
}

TEST(ExplorationMetrics, ConfigValidation) {
  murmur::config::Issues ok;
  ExplorationMetrics::Config{}.validate(ok);
  EXPECT_TRUE(ok.empty());
  ExplorationMetrics::Config bad;
  bad.levels = {0.5, 1.5};
  murmur::config::Issues issues;
  bad.validate(issues);
  ASSERT_EQ(issues.all().size(), 1u);
  EXPECT_EQ(issues.all()[0].key, "levels");
}

}  // namespace
}  // namespace murmur::monitor
