// The robot's network keys (docs/sharing.md): the ingest limits and the support threshold read
// from YAML, written back as the effective configuration and read again; bad values named by
// key; the ingest counters as the robot puts them into its telemetry.

#include <gtest/gtest.h>

#include <string>

#include "common/config/scenario_document.h"
#include "robot_agent/app/robot_agent_app.h"
#include "robot_agent/app/robot_agent_config.h"

namespace murmur::robot_agent {
namespace {

RobotAgentConfig read(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  RobotAgentConfig config;
  config::ScenarioDocument::parse(yaml, overrides).read(config);
  return config;
}

std::string errorOf(const std::string& yaml) {
  try {
    read(yaml);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotAgentConfig, IngestLimitsAndSupportThresholdRoundTrip) {
  const RobotAgentConfig defaults = read("{}");
  EXPECT_EQ(defaults.network.ingest.bytes_per_s, sharing::IngestLimiter::Config{}.bytes_per_s);
  EXPECT_EQ(defaults.network.outbox.support_min_relative_change, sharing::MapOutbox::Config{}.support_min_relative_change);

  const RobotAgentConfig set = read(
      "network:\n  ingest:\n    bytes_per_s: 50000\n    burst_bytes: 5000000\n    max_sample_bytes: 65536\n"
      "    max_senders: 12\n  ingest_log_period_s: 5\n  outbox:\n    support_min_relative_change: 0.1\n",
      {"network.outbox.support_flush_period_s=3.5"});
  EXPECT_EQ(set.network.ingest.bytes_per_s, 50000.0);
  EXPECT_EQ(set.network.ingest.burst_bytes, 5.0e6);
  EXPECT_EQ(set.network.ingest.max_sample_bytes, 65536U);
  EXPECT_EQ(set.network.ingest.max_senders, 12U);
  EXPECT_EQ(set.network.ingest_log_period_s, 5.0);
  EXPECT_EQ(set.network.outbox.support_min_relative_change, 0.1);
  EXPECT_EQ(set.network.outbox.support_flush_period_s, 3.5);

  // The effective configuration a robot logs reads back to the same values.
  const RobotAgentConfig again = read(config::ScenarioDocument::effective(set));
  EXPECT_EQ(again.network.ingest.bytes_per_s, set.network.ingest.bytes_per_s);
  EXPECT_EQ(again.network.ingest.burst_bytes, set.network.ingest.burst_bytes);
  EXPECT_EQ(again.network.ingest.max_sample_bytes, set.network.ingest.max_sample_bytes);
  EXPECT_EQ(again.network.ingest.max_senders, set.network.ingest.max_senders);
  EXPECT_EQ(again.network.ingest_log_period_s, set.network.ingest_log_period_s);
  EXPECT_EQ(again.network.outbox.support_min_relative_change, set.network.outbox.support_min_relative_change);
  EXPECT_EQ(again.network.outbox.support_flush_period_s, set.network.outbox.support_flush_period_s);
}

TEST(RobotAgentConfig, BadNetworkValuesAreNamed) {
  EXPECT_NE(errorOf("network:\n  ingest:\n    bytes_per_s: 0\n").find("network.ingest.bytes_per_s"), std::string::npos);
  EXPECT_NE(errorOf("network:\n  ingest:\n    burst_bytes: 10\n").find("network.ingest.burst_bytes"), std::string::npos);
  EXPECT_NE(errorOf("network:\n  ingest_log_period_s: -1\n").find("network.ingest_log_period_s"), std::string::npos);
  EXPECT_NE(errorOf("network:\n  outbox:\n    support_min_relative_change: -0.5\n")
                .find("network.outbox.support_min_relative_change"),
            std::string::npos);
  EXPECT_NE(errorOf("network:\n  outbox:\n    support_flush_period_s: 0\n").find("network.outbox.support_flush_period_s"),
            std::string::npos);
  EXPECT_NE(errorOf("network:\n  ingest:\n    per_second: 5\n").find("unknown key"), std::string::npos);
}

TEST(RobotAgentTelemetry, CarriesTheIngestCountsSummedOverSenders) {
  IngestReport report;
  sharing::IngestCounts a;
  a.accepted_samples = 10;
  a.accepted_bytes = 4000;
  a.over_rate_samples = 3;
  a.claimed_robot = 2;
  sharing::IngestCounts b;
  b.accepted_samples = 5;
  b.accepted_bytes = 600;
  b.too_large_samples = 1;
  b.claimed_robot = 3;
  report.by_sender[sharing::SenderKey{1}] = a;
  report.by_sender[sharing::SenderKey{2}] = b;
  report.over_rate_samples = 3;
  report.too_large_samples = 1;
  report.untracked_dropped = 7;
  report.queue_dropped = 2;
  msg::Telemetry t;
  setIngestCounts(t, report);
  EXPECT_EQ(t.ingest_accepted_samples(), 15U);
  EXPECT_EQ(t.ingest_accepted_bytes(), 4600U);
  EXPECT_EQ(t.ingest_over_rate_samples(), 3U);
  EXPECT_EQ(t.ingest_too_large_samples(), 1U);
  EXPECT_EQ(t.ingest_untracked_dropped(), 7U);
  EXPECT_EQ(t.ingest_queue_dropped(), 2U);
  EXPECT_EQ(ingestDropped(report), 13U);

  // The fields survive the wire (CDR) like every other telemetry field.
  msg::TelemetryPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&t)());
  ASSERT_TRUE(type.serialize(&t, &payload));
  msg::Telemetry back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  EXPECT_EQ(back.ingest_accepted_samples(), 15U);
  EXPECT_EQ(back.ingest_over_rate_samples(), 3U);
  EXPECT_EQ(back.ingest_queue_dropped(), 2U);
}

}  // namespace
}  // namespace murmur::robot_agent
