// RunRecorder's run.mcap as Foxglove reads it (the format's reference reader and Foxglove's IDL
// decoder, tests/common/read_mcap.cjs): a TEAM sample decodes by its topic's IDL, a pose is a
// FrameTransform, a component is an ellipsoid of its covariance's axes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include <Eigen/Geometry>

#include "common/dds/topics.h"
#include "common/recording/mcap_reader.h"
#include "idl/telemetryPubSubTypes.h"
#include "monitor/recording/run_recorder.h"
#include "tests/support/mcap_reference.h"

namespace murmur::monitor {
namespace {

std::vector<std::uint8_t> cdrOf(msg::Telemetry& t) {
  msg::TelemetryPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&t)());
  EXPECT_TRUE(type.serialize(&t, &payload));
  return {payload.data, payload.data + payload.length};
}

/// The messages of `r` by topic.
std::map<std::string, std::vector<nlohmann::json>> byTopic(const nlohmann::json& r) {
  std::map<int, std::string> topic_of;
  for (const nlohmann::json& c : r["channels"]) topic_of[c["id"].get<int>()] = c["topic"].get<std::string>();
  std::map<std::string, std::vector<nlohmann::json>> out;
  for (const nlohmann::json& m : r["messages"]) out[topic_of[m["channel"].get<int>()]].push_back(m);
  return out;
}

TEST(RunRecorder, SamplesPosesAndEllipsoidsReadBackAsFoxgloveReadsThem) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "murmur_test_run_recorder.mcap";
  // A component with standard deviations 0.2, 0.1, 0.05 m along axes turned 30 degrees about z.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 6.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  MapEllipse surface;
  surface.robot = 2;
  surface.mean_W = {1.0, -2.0, 0.5};
  surface.cov_W = R * Eigen::Vector3d(0.04, 0.01, 0.0025).asDiagonal() * R.transpose();
  MapEllipse free_space = surface;
  free_space.in_range = false;
  {
    std::ofstream file(path, std::ios::binary);
    RunRecorder recorder(RunRecorder::Config{}, file);
    msg::Telemetry t;
    t.robot(3);
    t.x_m(4.5F);
    t.stamp_ns(2'500'000'000ULL);
    EXPECT_TRUE(recorder.records(dds::Topic::kTelemetry));
    recorder.teamSample(dds::Topic::kTelemetry, 2.6, cdrOf(t));
    recorder.pose(3, 2.5, {4.5, 0.0, 1.0}, M_PI / 2.0);
    const std::vector<MapEllipse> components{surface, free_space};
    recorder.mapComponents(3.0, components);
    recorder.finish();
    EXPECT_EQ(recorder.messages(), 3U);
  }
  const nlohmann::json r = testing::readMcapWithReference(path);
  ASSERT_FALSE(r.is_null());
  auto topics = byTopic(r);
  {  // murmur's own stream reader (the replay's) finds what the reference reader finds
    std::ifstream in(path, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const recording::McapContents own = recording::readMcap(bytes);
    std::map<std::string, std::size_t> own_counts;
    for (const recording::McapMessage& m : own.messages) ++own_counts[own.channels.at(m.channel).topic];
    EXPECT_EQ(own_counts.size(), topics.size());
    for (const auto& [topic, list] : topics) EXPECT_EQ(own_counts[topic], list.size()) << topic;
    EXPECT_TRUE(own.summary_crc_checked);
  }
  std::filesystem::remove(path);

  ASSERT_EQ(topics["murmur/team/telemetry"].size(), 1U);
  const nlohmann::json& sample = topics["murmur/team/telemetry"][0];
  EXPECT_EQ(sample["logTime"].get<std::string>(), "2600000000");
  EXPECT_EQ(sample["decoded"]["robot"].get<int>(), 3);
  EXPECT_FLOAT_EQ(sample["decoded"]["x_m"].get<float>(), 4.5F);

  ASSERT_EQ(topics["/robots/robot_3/pose"].size(), 1U);
  const nlohmann::json& pose = topics["/robots/robot_3/pose"][0]["decoded"];
  EXPECT_EQ(pose["child_frame_id"].get<std::string>(), "robot_3");
  EXPECT_EQ(pose["timestamp"]["sec"].get<int>(), 2);
  EXPECT_EQ(pose["timestamp"]["nsec"].get<int>(), 500'000'000);
  EXPECT_NEAR(pose["rotation"]["z"].get<double>(), std::sqrt(0.5), 1e-6);  // yaw 90 degrees
  EXPECT_NEAR(pose["rotation"]["w"].get<double>(), std::sqrt(0.5), 1e-6);

  // The surface component only, as a 2-sigma ellipsoid: sizes 4 sigma along its own axes.
  ASSERT_EQ(topics["/map/components"].size(), 1U);
  const nlohmann::json& entity = topics["/map/components"][0]["decoded"]["entities"][0];
  EXPECT_EQ(entity["frame_id"].get<std::string>(), "world");
  ASSERT_EQ(entity["spheres"].size(), 1U);
  const nlohmann::json& s = entity["spheres"][0];
  EXPECT_NEAR(s["pose"]["position"]["x"].get<double>(), 1.0, 1e-12);
  const Eigen::Quaterniond q(s["pose"]["orientation"]["w"].get<double>(), s["pose"]["orientation"]["x"].get<double>(),
                             s["pose"]["orientation"]["y"].get<double>(), s["pose"]["orientation"]["z"].get<double>());
  const Eigen::Vector3d size(s["size"]["x"].get<double>(), s["size"]["y"].get<double>(), s["size"]["z"].get<double>());
  // Each local axis, turned by the orientation, is the world axis of the standard deviation its
  // size gives: the ellipsoid reproduces the covariance.
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d axis = q * Eigen::Vector3d::Unit(k);
    const double sigma = size[k] / 4.0;
    cov += sigma * sigma * axis * axis.transpose();
  }
  EXPECT_LE((cov - surface.cov_W).norm(), 1e-9) << cov;
}

TEST(RunRecorder, ExcludedKindsAndTheBudgetLeaveSamplesOut) {
  RunRecorder::Config c;
  c.exclude = {"telemetry", "map"};
  c.max_mb = 1e-3;  // 1000 bytes: past the header and a few poses
  std::ostringstream out;
  RunRecorder recorder(c, out);
  EXPECT_FALSE(recorder.records(dds::Topic::kTelemetry));
  EXPECT_TRUE(recorder.records(dds::Topic::kMapDelta));
  for (int i = 0; i < 200; ++i) recorder.pose(1, 0.1 * i, {0, 0, 0}, 0.0);
  EXPECT_GT(recorder.overBudget(), 0U);
  EXPECT_EQ(recorder.messages() + recorder.overBudget(), 200U);
  config::Issues issues;
  c.exclude = {"frames"};
  c.validate(issues);
  EXPECT_FALSE(issues.empty());
}

}  // namespace
}  // namespace murmur::monitor
