// Regression for fuzzing finding 1 (docs/security.md): the generated deserialize throws Fast
// CDR's BadParamException for an unknown encapsulation or a bool byte other than 0/1. A sender
// of such samples on the wire must not crash or block a TypedReader: every malformed sample is
// dropped and counted, and every well-formed sample around them arrives.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "common/dds/typed_reader.h"
#include "idl/clockPubSubTypes.h"
#include "tests/support/test_domain.h"

namespace murmur::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;
constexpr int kGood = 10;
constexpr auto kTimeout = std::chrono::seconds(20);

/// Sends raw payload bytes under the Ack type's name: what a broken or hostile writer puts on the wire.
class RawAckType : public fdds::TopicDataType {
 public:
  RawAckType() {
    setName(msg::AckPubSubType().getName());
    m_typeSize = 4096;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, Payload* payload) override {
    const auto* bytes = static_cast<std::string*>(data);
    if (bytes->size() > payload->max_size) return false;
    std::memcpy(payload->data, bytes->data(), bytes->size());
    payload->length = static_cast<std::uint32_t>(bytes->size());
    return true;
  }
  bool deserialize(Payload* /*payload*/, void* /*data*/) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<std::string*>(data)->size()); };
  }
  void* createData() override { return new std::string(); }
  void deleteData(void* data) override { delete static_cast<std::string*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::string goodAck(std::uint32_t tick) {
  msg::Ack ack;
  ack.robot(1);
  ack.tick(tick);
  msg::AckPubSubType type;
  Payload payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&ack, &payload));
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

TEST(MalformedSample, ThrowingDeserializationIsDroppedCountedAndDoesNotBlockTheReader) {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  testing::TestDomains domains;
  DdsConfig config;
  config.sim_domain = domains.sim();
  config.team_domain = domains.team();
  const std::string source = MURMUR_SOURCE_DIR;
  const std::string bad_encapsulation = readFile(source + "/tests/fuzz/regressions/cdr_ack/bad_encapsulation");
  ASSERT_FALSE(bad_encapsulation.empty());
  std::string bad_kind = goodAck(99);
  bad_kind[1] = '\x55';  // a well-formed Ack behind an unknown encapsulation kind

  DdsNode tx(Domain::kSim, config, "raw_sender");
  DdsNode rx(Domain::kSim, config, "receiver");
  TypedReader<msg::AckPubSubType> reader(rx, Topic::kAck, 1024);
  fdds::TypeSupport raw(new RawAckType());
  fdds::Topic* topic = tx.topic(topicName(Topic::kAck), raw);
  fdds::DataWriter* writer = tx.dataPublisher()->create_datawriter(topic, writerQos(Topic::kAck, config));
  ASSERT_NE(writer, nullptr);
  const auto deadline = std::chrono::steady_clock::now() + kTimeout;
  // Matching is seen by each side on its own: the writer drops (volatile) what it writes
  // before it has matched the reader, so wait for both sides.
  fdds::PublicationMatchedStatus writer_matched;
  const auto both_matched = [&] {
    writer->get_publication_matched_status(writer_matched);
    return reader.matchedWriters() > 0 && writer_matched.current_count > 0;
  };
  while (!both_matched() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(reader.matchedWriters(), 0);
  ASSERT_GT(writer_matched.current_count, 0) << "the raw writer never matched the reader";

  for (int i = 1; i <= kGood; ++i) {
    std::string bad = i % 2 == 0 ? bad_encapsulation : bad_kind;
    std::string good = goodAck(static_cast<std::uint32_t>(i));
    ASSERT_TRUE(writer->write(&bad));
    ASSERT_TRUE(writer->write(&good));
  }
  std::vector<std::uint32_t> ticks;
  while (ticks.size() < kGood && std::chrono::steady_clock::now() < deadline) {
    for (auto& r : reader.queue().drain()) ticks.push_back(r.message.tick());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(ticks.size(), static_cast<std::size_t>(kGood)) << "well-formed samples after a malformed one were lost";
  for (int i = 0; i < kGood; ++i) EXPECT_EQ(ticks[static_cast<std::size_t>(i)], static_cast<std::uint32_t>(i + 1));
  EXPECT_EQ(reader.errors(), static_cast<std::uint64_t>(kGood)) << "every malformed sample is counted";
  tx.dataPublisher()->delete_datawriter(writer);
}

}  // namespace
}  // namespace murmur::dds
