#include <gtest/gtest.h>

#include <chrono>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "common/dds/dds_node.h"
#include "common/dds/typed_reader.h"
#include "common/dds/typed_writer.h"
#include "idl/point_deltaPubSubTypes.h"
#include "tests/support/test_domain.h"

namespace murmur::dds {
namespace {

constexpr int kBandwidthBytesPerS = 20000;
constexpr int kMessages = 10;
constexpr int kPointsPerMessage = 833;  // 833 * 12 B = 10 kB each, 100 kB in all

msg::PointDelta makeMessage(std::uint32_t seq) {
  msg::PointDelta m;
  m.robot(1);
  m.seq(seq);
  m.hits_m().resize(kPointsPerMessage);
  for (int i = 0; i < kPointsPerMessage; ++i) {
    m.hits_m()[static_cast<std::size_t>(i)].x(static_cast<float>(seq));
    m.hits_m()[static_cast<std::size_t>(i)].y(static_cast<float>(i));
  }
  return m;
}

TEST(FlowController, LimitsTheWriterAndDeliversEverything) {
  // Both participants live in this process: without this, Fast DDS would hand samples over
  // in memory and bypass the transport and its flow controller.
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  testing::TestDomains domains;
  DdsConfig limited;
  limited.sim_domain = domains.sim();
  limited.team_domain = domains.team();
  limited.team.bandwidth_bytes_per_s = kBandwidthBytesPerS;
  DdsConfig open = limited;
  open.team.bandwidth_bytes_per_s = 0;

  DdsNode sender(Domain::kTeam, limited, "flow_sender");
  DdsNode receiver(Domain::kTeam, open, "flow_receiver");
  TypedReader<msg::PointDeltaPubSubType> reader(receiver, Topic::kPointDelta, 64);
  TypedWriter<msg::PointDeltaPubSubType> writer(sender, Topic::kPointDelta);
  const auto match_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (writer.matchedReaders() == 0 && std::chrono::steady_clock::now() < match_deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(writer.matchedReaders(), 0) << "reader and writer never matched";

  std::uint64_t payload = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 1; i <= kMessages; ++i) {
    ASSERT_TRUE(writer.write(makeMessage(static_cast<std::uint32_t>(i))));
    payload += writer.serializedSize(makeMessage(static_cast<std::uint32_t>(i)));
  }
  EXPECT_GE(payload, 100000U);

  int received = 0;
  const auto deadline = start + std::chrono::seconds(60);
  while (received < kMessages && std::chrono::steady_clock::now() < deadline) {
    if (auto sample = reader.queue().popFor(std::chrono::milliseconds(100))) {
      ++received;
      EXPECT_EQ(sample->message, makeMessage(static_cast<std::uint32_t>(received))) << "sample " << received << " differs";
    }
  }
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(received, kMessages) << "not everything was delivered";
  // A limit, not a speed: 100 kB at 20 kB/s cannot arrive in less than ~5 s; allow the
  // first period's burst.
  EXPECT_GE(elapsed_s, 4.0) << "the flow controller did not limit the writer";
  RecordProperty("elapsed_s", std::to_string(elapsed_s));
  std::printf("100 kB delivered through a %d B/s flow controller in %.2f s\n", kBandwidthBytesPerS, elapsed_s);
}

}  // namespace
}  // namespace murmur::dds
