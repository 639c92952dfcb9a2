#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "common/recording/mcap_reader.h"
#include "common/recording/mcap_writer.h"

namespace murmur::recording {
namespace {

std::vector<std::uint8_t> bytesOf(const std::string& s) { return {s.begin(), s.end()}; }

/// A recording of two schemas, three channels and `n` messages in chunks of about 2 kB.
std::vector<std::uint8_t> recording(int n) {
  std::ostringstream file;
  {
    McapWriter writer(file, "test", 2048);
    const std::uint16_t idl = writer.addSchema("murmur::msg::Telemetry", "omgidl", std::string("struct Telemetry { uint16 robot; };"));
    const std::uint16_t json = writer.addSchema("foxglove.SceneUpdate", "jsonschema", std::string("{}"));
    const std::uint16_t a = writer.addChannel("murmur/team/telemetry", "cdr", idl, {{"robot", "1"}, {"qos", "best_effort"}});
    const std::uint16_t b = writer.addChannel("/map/components", "json", json);
    const std::uint16_t c = writer.addChannel("/raw", "", 0);
    for (int i = 0; i < n; ++i) {
      const std::uint64_t t = 1'000'000ULL * static_cast<std::uint64_t>(i);
      writer.write(i % 3 == 0 ? a : (i % 3 == 1 ? b : c), t, "message " + std::to_string(i));
    }
  }
  return bytesOf(file.str());
}

TEST(McapReader, ReadsBackEverySchemaChannelAndMessageTheWriterWrote) {
  constexpr int kMessages = 500;
  const std::vector<std::uint8_t> file = recording(kMessages);
  const McapContents got = readMcap(file);
  EXPECT_EQ(got.profile, "");
  EXPECT_EQ(got.library, "test");
  ASSERT_EQ(got.schemas.size(), 2U);
  EXPECT_EQ(got.schemas.at(1).name, "murmur::msg::Telemetry");
  EXPECT_EQ(got.schemas.at(1).encoding, "omgidl");
  EXPECT_EQ(std::string(got.schemas.at(1).data.begin(), got.schemas.at(1).data.end()), "struct Telemetry { uint16 robot; };");
  ASSERT_EQ(got.channels.size(), 3U);
  EXPECT_EQ(got.channels.at(0).topic, "murmur/team/telemetry");
  EXPECT_EQ(got.channels.at(0).message_encoding, "cdr");
  EXPECT_EQ(got.channels.at(0).schema_id, 1);
  EXPECT_EQ(got.channels.at(0).metadata.at("qos"), "best_effort");
  EXPECT_EQ(got.channels.at(2).schema_id, 0);
  ASSERT_EQ(got.messages.size(), static_cast<std::size_t>(kMessages));
  EXPECT_GT(got.chunks, 5U) << "the 2 kB chunks were not all opened";
  EXPECT_TRUE(got.summary_crc_checked);
  std::map<std::uint16_t, std::uint32_t> next_sequence;
  for (int i = 0; i < kMessages; ++i) {
    const McapMessage& m = got.messages[static_cast<std::size_t>(i)];
    EXPECT_EQ(m.channel, i % 3);
    EXPECT_EQ(m.log_time_ns, 1'000'000ULL * static_cast<std::uint64_t>(i));
    EXPECT_EQ(m.publish_time_ns, m.log_time_ns);
    EXPECT_EQ(m.sequence, next_sequence[m.channel]++) << "per-channel sequence numbers";
    EXPECT_EQ(std::string(m.data.begin(), m.data.end()), "message " + std::to_string(i));
  }
}

TEST(McapReader, AnEmptyRecordingHasItsHeaderAndNoMessages) {
  std::ostringstream file;
  { McapWriter writer(file, "empty"); }
  const McapContents got = readMcap(bytesOf(file.str()));
  EXPECT_EQ(got.library, "empty");
  EXPECT_TRUE(got.messages.empty());
  EXPECT_EQ(got.chunks, 0U);
}

TEST(McapReader, ACorruptByteInAChunkIsACrcErrorNamingTheChunk) {
  std::vector<std::uint8_t> file = recording(100);
  const std::string text(file.begin(), file.end());
  const std::size_t at = text.find("message 42");
  ASSERT_NE(at, std::string::npos);
  file[at + 8] ^= 0x01;  // '4' -> '5': same length, other content
  try {
    readMcap(file);
    FAIL() << "a corrupt chunk was read";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("chunk CRC mismatch"), std::string::npos) << e.what();
  }
}

TEST(McapReader, ACorruptSummaryIsACrcError) {
  std::vector<std::uint8_t> file = recording(30);
  // The summary repeats the channel's topic after the data end: corrupt that copy (the last one).
  const std::string text(file.begin(), file.end());
  const std::size_t at = text.rfind("murmur/team/telemetry");
  ASSERT_NE(at, text.find("murmur/team/telemetry")) << "no summary copy of the channel";
  file[at] ^= 0x01;
  EXPECT_THROW(
      {
        try {
          readMcap(file);
        } catch (const McapError& e) {
          EXPECT_NE(std::string(e.what()).find("summary CRC mismatch"), std::string::npos) << e.what();
          throw;
        }
      },
      McapError);
}

TEST(McapReader, TruncatedAndForeignFilesAreErrorsNotCrashes) {
  const std::vector<std::uint8_t> file = recording(50);
  // Every truncation point: an error, never a crash or a partial success.
  for (std::size_t keep = 0; keep < file.size(); keep += 37) {
    const std::span<const std::uint8_t> cut(file.data(), keep);
    EXPECT_THROW(readMcap(cut), McapError) << "kept " << keep << " of " << file.size() << " bytes";
  }
  const std::vector<std::uint8_t> text = bytesOf("sim_s,robot,state\n1.0,1,exploring\n");
  try {
    readMcap(text);
    FAIL();
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("not an MCAP file"), std::string::npos) << e.what();
  }
}

TEST(McapReader, ARecordLengthPastTheEndIsAnErrorNamingItsOffset) {
  std::vector<std::uint8_t> file = recording(10);
  // The header record starts at byte 8: give it a length far past the file's end.
  file[8 + 1 + 6] = 0x7F;
  try {
    readMcap(file);
    FAIL();
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("at byte 8"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace murmur::recording
