#include <gtest/gtest.h>

#include <fstream>

#include "common/util/build_info.h"
#include "monitor/app/live_history.h"
#include "monitor/app/run_summary.h"
#include "tests/monitor/app/schema_check.h"

namespace murmur::monitor {
namespace {

constexpr double kRelTol = 1e-9;

nlohmann::json schema() {
  std::ifstream in(std::string(MURMUR_SOURCE_DIR) + "/monitor/app/summary_schema.json");
  return nlohmann::json::parse(in);
}

RunSummaryInputs inputs(bool with_wire, bool with_evaluation) {
  RunSummaryInputs in;
  in.scenario = "default";
  in.config_name = "three_robots";
  in.robots = 2;
  in.simulated_s = 20.0;
  in.wall_s = 10.0;
  in.payload[1]["map_delta"] = {200, 40000};
  in.payload[1]["components"] = {200, 30000};  // the MapDeltas' two parts (docs/monitor.md)
  in.payload[1]["supports"] = {50, 10000};
  in.payload[1]["telemetry"] = {20, 4000};
  in.payload[2]["view_delta"] = {10, 2000};
  if (with_wire) {
    in.wire_measured = true;
    in.wire[1] = {400, 80000, 0.0};
    in.wire_by_kind[1] = {{"map_delta", 50000.0}, {"components", 37500.0}, {"supports", 12500.0}, {"view_delta", 0.0}, {"telemetry", 6000.0}, {"point_delta", 0.0},
                          {"statistics", 4000.0}, {"protocol", 20000.0}, {"total", 80000.0}};
  }
  if (with_evaluation) {
    ExplorationMetrics metrics;
    for (int i = 0; i <= 20; ++i) metrics.add(i, 1000.0 - 10.0 * i, 10.0 * i);
    in.exploration = metrics.summary();
    in.box_bits = 1000.0;
    in.coverage = CoverageSummary{.reachable_m3 = 500.0, .observed_m3 = 400.0, .reachable_fraction = 0.8,
                                  .time_to_level = {{0.5, 12.5}, {0.9, std::nullopt}}};
  }
  RobotStatus s;
  s.robot = 1;
  s.stamp_s = 20.0;
  s.components = 300;
  s.own_components = 200;
  s.novel_points_bytes = 240000;
  s.raw_depth_bytes = 7680000;
  s.rejected_messages = 2;
  in.last_status[1] = s;
  in.components_overheard = 310;
  in.views_known = 17;
  in.frames_evaluated = 400;
  return in;
}

TEST(RunSummary, ValidatesAgainstTheDocumentedSchema) {
  testing::SchemaCheck check(schema());
  for (bool wire : {false, true})
    for (bool evaluation : {false, true}) {
      const nlohmann::json summary = buildRunSummary(inputs(wire, evaluation));
      const auto problems = check.problems(summary);
      EXPECT_TRUE(problems.empty()) << "wire " << wire << ", evaluation " << evaluation << ": " << nlohmann::json(problems).dump(1);
    }
  // The checker itself finds a broken document.
  nlohmann::json broken = buildRunSummary(inputs(true, true));
  broken.erase("traffic");
  broken["robots"] = "two";
  EXPECT_EQ(check.problems(broken).size(), 2U);
}

TEST(RunSummary, NamesTheBuildItCameFrom) {
  const nlohmann::json summary = buildRunSummary(inputs(false, false));
  EXPECT_EQ(summary["build"]["version"], util::buildVersion());
  EXPECT_EQ(summary["build"]["commit"], util::buildCommit());
}

TEST(RunSummary, RatesPerSimulatedSecondAndTotals) {
  const nlohmann::json s = buildRunSummary(inputs(true, true));
  EXPECT_NEAR(s["real_time_factor"].get<double>(), 2.0, kRelTol);
  const nlohmann::json& r1 = s["traffic"]["per_robot"]["1"];
  EXPECT_NEAR(r1["payload_bytes_per_s"]["map_delta"].get<double>(), 2000.0, kRelTol);
  EXPECT_NEAR(r1["payload_bytes_per_s"]["components"].get<double>(), 1500.0, kRelTol);
  EXPECT_NEAR(r1["payload_bytes_per_s"]["supports"].get<double>(), 500.0, kRelTol);
  EXPECT_NEAR(r1["payload_bytes_per_s"]["total"].get<double>(), 2200.0, kRelTol);  // a MapDelta counted once
  EXPECT_EQ(r1["samples"]["map_delta"], 200);
  EXPECT_EQ(r1["samples"]["supports"], 50);
  EXPECT_EQ(s["traffic"]["per_robot"]["2"]["payload_bytes"]["components"], 0);
  EXPECT_NEAR(s["traffic"]["team"]["payload_bytes_per_s"]["supports"].get<double>(), 500.0, kRelTol);
  EXPECT_NEAR(r1["wire_bytes_per_s"].get<double>(), 4000.0, kRelTol);
  EXPECT_EQ(s["traffic"]["per_robot"]["2"]["wire_bytes"], 0);  // measured, and it sent nothing we heard
  EXPECT_NEAR(s["traffic"]["team"]["payload_bytes_per_s"]["total"].get<double>(), 2300.0, kRelTol);
  EXPECT_NEAR(s["counterfactual"]["per_robot"]["1"]["novel_points_bytes_per_s"].get<double>(), 12000.0, kRelTol);
  EXPECT_NEAR(s["counterfactual"]["team"]["raw_depth_bytes_per_s"].get<double>(), 384000.0, kRelTol);
  EXPECT_EQ(s["rejected_messages"]["total"], 2);
  EXPECT_TRUE(s["components"]["per_robot"]["2"]["own"].is_null());
  EXPECT_NEAR(s["entropy"]["final_reduction_bits"].get<double>(), 200.0, kRelTol);
  EXPECT_NEAR(s["entropy"]["time_to_fraction_s"]["0.9"].get<double>(), 18.0, 1e-6);
  const nlohmann::json no_wire = buildRunSummary(inputs(false, false));
  EXPECT_TRUE(no_wire["traffic"]["per_robot"]["1"]["wire_bytes_per_s"].is_null());
  EXPECT_TRUE(no_wire["entropy"].is_null());
}

TEST(RunSummary, CoverageOfTheReachableVolume) {
  const nlohmann::json s = buildRunSummary(inputs(false, true));
  const nlohmann::json& c = s["coverage"];
  EXPECT_NEAR(c["reachable_m3"].get<double>(), 500.0, kRelTol);
  EXPECT_NEAR(c["observed_m3"].get<double>(), 400.0, kRelTol);
  EXPECT_NEAR(c["reachable_fraction"].get<double>(), 0.8, kRelTol);
  EXPECT_NEAR(c["time_to_reachable_fraction_s"]["0.5"].get<double>(), 12.5, kRelTol);
  EXPECT_TRUE(c["time_to_reachable_fraction_s"]["0.9"].is_null());
  EXPECT_TRUE(buildRunSummary(inputs(false, false))["coverage"].is_null());
}

TEST(LiveHistory, SeriesAlignedWithNullsAndDecimatedWhenFull) {
  LiveHistory history(LiveHistory::Config{10});
  for (int i = 0; i < 25; ++i) {
    LivePoint p;
    p.sim_s = i;
    p.payload_bytes_per_s[1]["map_delta"] = 100.0 * i;
    if (i >= 20) p.payload_bytes_per_s[2]["telemetry"] = 5.0;  // robot 2 appears late
    p.payload_bytes = 1000.0 * i;
    history.add(p);
  }
  EXPECT_LE(history.size(), 10U);
  const nlohmann::json j = history.json();
  const auto& t = j["sim_s"];
  EXPECT_EQ(t.back(), 24.0);  // the newest point survives decimation
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(j["payload_bytes_per_s"]["1"]["map_delta"].size(), t.size());
  EXPECT_EQ(j["payload_bytes_per_s"]["2"]["telemetry"].size(), t.size());
  EXPECT_TRUE(j["payload_bytes_per_s"]["2"]["telemetry"][0].is_null());
  EXPECT_TRUE(j["cumulative"]["wire_bytes"][0].is_null());
}

TEST(RunSummary, WireBytesPerKindPerSimulatedSecond) {
  const nlohmann::json s = buildRunSummary(inputs(true, false));
  const nlohmann::json& by_kind = s["traffic"]["per_robot"]["1"]["wire_bytes_per_s_by_kind"];
  ASSERT_TRUE(by_kind.is_object()) << s.dump(1);
  EXPECT_NEAR(by_kind["map_delta"].get<double>(), 50000.0 / 20.0, kRelTol);
  EXPECT_NEAR(by_kind["components"].get<double>(), 37500.0 / 20.0, kRelTol);
  EXPECT_NEAR(by_kind["supports"].get<double>(), 12500.0 / 20.0, kRelTol);
  EXPECT_NEAR(by_kind["protocol"].get<double>(), 20000.0 / 20.0, kRelTol);
  EXPECT_NEAR(by_kind["total"].get<double>(), s["traffic"]["per_robot"]["1"]["wire_bytes_per_s"].get<double>(), kRelTol);
  EXPECT_EQ(s["traffic"]["wire_by_kind_method"], "apportioned");
  EXPECT_NEAR(s["traffic"]["team"]["wire_bytes_per_s_by_kind"]["statistics"].get<double>(), 4000.0 / 20.0, kRelTol);
  // Not measured: null, never a made-up number.
  const nlohmann::json none = buildRunSummary(inputs(false, false));
  EXPECT_TRUE(none["traffic"]["per_robot"]["1"]["wire_bytes_per_s_by_kind"].is_null());
  EXPECT_TRUE(none["traffic"]["team"]["wire_bytes_per_s_by_kind"].is_null());
  EXPECT_TRUE(none["traffic"]["wire_by_kind_method"].is_null());
}

}  // namespace
}  // namespace murmur::monitor
