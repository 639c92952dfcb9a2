// A flooding teammate (issue #9): robot 3 sends 10x the normal delta rate to robot 1 over DDS
// while robot 2 sends at the normal rate. Robot 1's ingest limiter (fake clock) keeps what it
// accepts from robot 3 within the configured budget, drops and counts the rest, never drops
// robot 2's deltas, its receive queue never overflows, and its map equals the map made from
// exactly the deltas it accepted.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <map>
#include <set>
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

constexpr int kTeam = 3;
constexpr int kComponentsPerDelta = 20;
constexpr double kStepS = 0.1;              ///< fake seconds per step
constexpr int kSteps = 30;                  ///< 3 fake seconds
constexpr int kNormalDeltasPerStep = 1;     ///< 10 deltas/s
constexpr int kFloodDeltasPerStep = 10;     ///< 10x
constexpr auto kDeliveryTimeout = std::chrono::seconds(20);

std::vector<mapping::GaussianComponent> components(std::uint16_t robot, int n, std::uint32_t first) {
  std::vector<mapping::GaussianComponent> out;
  for (int i = 0; i < n; ++i) {
    mapping::GaussianComponent c;
    c.id = mapping::ComponentId::make(robot, 1, first + static_cast<std::uint32_t>(i));
    c.support = 20.0F + static_cast<float>(i);
    c.origin_W = Eigen::Vector3f(1.0F, 2.0F, 1.0F);
    // Within the codec's +-32 m of the origin for every counter the test uses.
    const std::uint32_t k = first + static_cast<std::uint32_t>(i);
    c.mean_W = Eigen::Vector3f(2.0F + 0.005F * static_cast<float>(k % 2000), 3.0F + 0.5F * static_cast<float>(k / 2000) + 0.1F * robot, 1.0F);
    c.covariance = Eigen::Vector3f(0.04F, 0.01F, 0.02F).asDiagonal();
    out.push_back(*mapping::component_quantizer::snap(c));
  }
  return out;
}

sharing::TeamDelta teamDelta(std::uint16_t sender, std::uint32_t seq) {
  sharing::TeamDelta d;
  d.sender = sender;
  d.incarnation = 1;
  d.seq = seq;
  d.added = components(sender, kComponentsPerDelta, 1 + (seq - 1) * kComponentsPerDelta);
  return d;
}

MappingNode makeNode() {
  return MappingNode(mapping::FrameMapper::Config{}, sharing::TeamMapMerger::Config{}, sharing::MapOutbox::Config{}, sharing::TeamSync::Config{},
                     0.0, 1, 1, kTeam, {});
}

sharing::SenderKey keyOf(dds::DdsNode& node) {
  sharing::SenderKey key{};
  const auto& prefix = node.participant()->guid().guidPrefix.value;
  std::copy(prefix, prefix + key.size(), key.begin());
  return key;
}

std::uint64_t decided(const IngestReport& report, const sharing::SenderKey& key) {
  const auto it = report.by_sender.find(key);
  if (it == report.by_sender.end()) return 0;
  return it->second.accepted_samples + it->second.over_rate_samples + it->second.too_large_samples;
}

TEST(Flood, ATeammateAtTenTimesTheRateIsLimitedAndTheMapStaysCorrect) {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  testing::TestDomains domains;
  dds::DdsConfig config;
  config.sim_domain = domains.sim();
  config.team_domain = domains.team();

  dds::DdsNode normal_node(dds::Domain::kTeam, config, "robot_2");
  dds::DdsNode flood_node(dds::Domain::kTeam, config, "robot_3");
  dds::TypedWriter<msg::MapDeltaPubSubType> normal(normal_node, dds::Topic::kMapDelta);
  dds::TypedWriter<msg::MapDeltaPubSubType> flood(flood_node, dds::Topic::kMapDelta);
  const std::optional<msg::MapDelta> sample = MapDeltaCodec::encode(teamDelta(3, 1));
  ASSERT_TRUE(sample.has_value());
  const std::uint32_t delta_bytes = flood.serializedSize(*sample);

  // Budget: three times the normal rate, a burst of two seconds of normal traffic.
  sharing::IngestLimiter::Config limits;
  limits.bytes_per_s = 3.0 * kNormalDeltasPerStep / kStepS * delta_bytes;
  limits.burst_bytes = 2.0 * kNormalDeltasPerStep / kStepS * delta_bytes;
  limits.max_sample_bytes = 2 * delta_bytes;
  std::atomic<double> fake_now_s{100.0};
  RobotBus bus(config, 1, 1, limits, [&fake_now_s] { return fake_now_s.load(); });

  const auto match_deadline = std::chrono::steady_clock::now() + kDeliveryTimeout;
  while ((normal.matchedReaders() == 0 || flood.matchedReaders() == 0) && std::chrono::steady_clock::now() < match_deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(normal.matchedReaders(), 0);
  ASSERT_GT(flood.matchedReaders(), 0);

  MappingNode robot = makeNode();
  std::map<std::pair<std::uint16_t, std::uint32_t>, sharing::TeamDelta> sent;
  std::vector<std::pair<std::pair<std::uint16_t, std::uint32_t>, double>> accepted;  // (sender, seq), merge time; arrival order
  std::uint32_t normal_seq = 0;
  std::uint32_t flood_seq = 0;
  std::size_t largest_drain = 0;
  for (int step = 0; step < kSteps; ++step) {
    for (int i = 0; i < kNormalDeltasPerStep; ++i) {
      sharing::TeamDelta d = teamDelta(2, ++normal_seq);
      const std::optional<msg::MapDelta> wire = MapDeltaCodec::encode(d);
      ASSERT_TRUE(wire.has_value());
      ASSERT_TRUE(normal.write(*wire));
      sent.emplace(std::make_pair(std::uint16_t{2}, d.seq), std::move(d));
    }
    for (int i = 0; i < kFloodDeltasPerStep; ++i) {
      sharing::TeamDelta d = teamDelta(3, ++flood_seq);
      const std::optional<msg::MapDelta> wire = MapDeltaCodec::encode(d);
      ASSERT_TRUE(wire.has_value());
      ASSERT_TRUE(flood.write(*wire));
      sent.emplace(std::make_pair(std::uint16_t{3}, d.seq), std::move(d));
    }
    // Every sample of this step decided before the fake clock moves on.
    const auto deadline = std::chrono::steady_clock::now() + kDeliveryTimeout;
    while (std::chrono::steady_clock::now() < deadline) {
      const IngestReport report = bus.ingestReport();
      if (decided(report, keyOf(normal_node)) == normal_seq && decided(report, keyOf(flood_node)) == flood_seq) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_EQ(decided(bus.ingestReport(), keyOf(flood_node)), flood_seq) << "step " << step << ": samples not delivered";
    std::vector<DecodedDelta> drained = bus.drainMapDeltas();
    largest_drain = std::max(largest_drain, drained.size());
    for (const DecodedDelta& d : drained) {
      accepted.push_back({{d.delta.sender, d.delta.seq}, fake_now_s.load()});
      robot.onRemote(d.delta, d.undecodable, fake_now_s.load());
    }
    fake_now_s = fake_now_s.load() + kStepS;
  }

  const IngestReport report = bus.ingestReport();
  const sharing::IngestCounts normal_counts = report.by_sender.at(keyOf(normal_node));
  const sharing::IngestCounts flood_counts = report.by_sender.at(keyOf(flood_node));
  EXPECT_EQ(normal_counts.accepted_samples, normal_seq) << "the normal teammate lost deltas to the flooder";
  EXPECT_EQ(normal_counts.over_rate_samples, 0U);
  // The flooder's accepted bytes fit the budget over the fake time that passed.
  const double elapsed_s = kStepS * (kSteps - 1);
  EXPECT_LE(static_cast<double>(flood_counts.accepted_bytes), limits.burst_bytes + limits.bytes_per_s * elapsed_s);
  EXPECT_GT(flood_counts.over_rate_samples, flood_seq / 2U) << "most of a 10x flood over a 3x budget is dropped";
  EXPECT_EQ(flood_counts.accepted_samples + flood_counts.over_rate_samples, flood_seq);
  EXPECT_EQ(report.queue_dropped, 0U) << "the receive queue overflowed";
  // Memory bound: one drain never holds more than a full bucket plus one step's rate per sender.
  const double per_step_bound = (limits.burst_bytes + limits.bytes_per_s * kStepS) / delta_bytes;
  EXPECT_LE(static_cast<double>(largest_drain), 2.0 * per_step_bound);
  EXPECT_EQ(accepted.size(), normal_counts.accepted_samples + flood_counts.accepted_samples);

  // Oracle: the same accepted deltas, in the same order and at the same times, merged straight
  // from the sender's copies through the codec without DDS.
  MappingNode oracle = makeNode();
  for (const auto& [key, at_s] : accepted) {
    const std::optional<msg::MapDelta> wire = MapDeltaCodec::encode(sent.at(key));
    ASSERT_TRUE(wire.has_value());
    const DecodedDelta d = MapDeltaCodec::decode(*wire);
    oracle.onRemote(d.delta, d.undecodable, at_s);
  }
  EXPECT_EQ(robot.digest(), oracle.digest());
  EXPECT_EQ(robot.digest(), robot.scanDigest());
  EXPECT_EQ(robot.totals().rejected, 0U);
  EXPECT_EQ(robot.digest().first, accepted.size() * kComponentsPerDelta) << "every accepted component is in the map";
  RecordProperty("flood_accepted", std::to_string(flood_counts.accepted_samples));
  RecordProperty("flood_dropped", std::to_string(flood_counts.over_rate_samples));
}

}  // namespace
}  // namespace murmur::robot_agent
