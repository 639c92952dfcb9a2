// McapWriter against the format's reference reader (@mcap/core, run with node): what it wrote
// is what a stream reader and an indexed reader find, CRCs checked, and its CDR messages decode
// by their IDL schema as Foxglove decodes them.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/recording/mcap_writer.h"
#include "tests/support/mcap_reference.h"

namespace murmur::recording {
namespace {

std::string base64(std::span<const std::uint8_t> b) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < b.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t{b[i]} << 16) | (i + 1 < b.size() ? std::uint32_t{b[i + 1]} << 8 : 0U) |
                            (i + 2 < b.size() ? std::uint32_t{b[i + 2]} : 0U);
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < b.size() ? k[(n >> 6) & 63] : '=';
    out += i + 2 < b.size() ? k[n & 63] : '=';
  }
  return out;
}

std::span<const std::uint8_t> bytesOf(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(McapWriter, Crc32IsTheIeeeCrc) {
  EXPECT_EQ(crc32(bytesOf("123456789")), 0xCBF43926U);  // the standard check value
  EXPECT_EQ(crc32(bytesOf("56789"), crc32(bytesOf("1234"))), 0xCBF43926U);  // continued
  EXPECT_EQ(crc32({}), 0U);
}

TEST(McapWriter, TheReferenceReaderFindsEveryRecordStreamedAndIndexed) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "murmur_test_mcap_writer.mcap";
  const std::string idl = "module murmur { module msg { struct Pose { double x; double y; }; }; };";
  const std::string jsonschema = R"({"type":"object","properties":{"x":{"type":"number"}}})";
  std::vector<std::vector<std::uint8_t>> payloads;
  std::uint64_t size = 0;
  {
    std::ofstream file(path, std::ios::binary);
    McapWriter w(file, "murmur test", 256);  // small chunks: several of them
    const std::uint16_t cdr_schema = w.addSchema("murmur::msg::Pose", "omgidl", idl);
    const std::uint16_t json_schema = w.addSchema("Pose", "jsonschema", jsonschema);
    EXPECT_EQ(cdr_schema, 1);
    const std::uint16_t a = w.addChannel("murmur/team/pose", "cdr", cdr_schema, {{"robot", "1"}});
    const std::uint16_t b = w.addChannel("/poses", "json", json_schema);
    for (int i = 0; i < 50; ++i) {
      if (i % 2 == 0) {
        // CDR of Pose{x = i, y = -i / 2}: the little-endian encapsulation header, two doubles.
        std::vector<std::uint8_t> p{0x00, 0x01, 0x00, 0x00};
        for (const double d : {static_cast<double>(i), -0.5 * i}) {
          std::uint64_t bits = 0;
          std::memcpy(&bits, &d, sizeof d);
          for (int k = 0; k < 8; ++k) p.push_back(static_cast<std::uint8_t>(bits >> (8 * k)));
        }
        w.write(a, 1'000'000ULL * i, 1'000'000ULL * i + 5, p);
        payloads.push_back(p);
      } else {
        const std::string j = "{\"x\":" + std::to_string(i) + "}";
        w.write(b, 1'000'000ULL * i, j);
        payloads.emplace_back(j.begin(), j.end());
      }
    }
    EXPECT_EQ(w.messageCount(), 50U);
    w.finish();
    size = w.bytesWritten();
  }
  ASSERT_EQ(std::filesystem::file_size(path), size);

  const nlohmann::json r = testing::readMcapWithReference(path);
  ASSERT_FALSE(r.is_null());
  std::filesystem::remove(path);
  EXPECT_EQ(r["header"]["library"].get<std::string>(), "murmur test");
  ASSERT_EQ(r["schemas"].size(), 2U);
  EXPECT_EQ(r["schemas"][0]["name"].get<std::string>(), "murmur::msg::Pose");
  EXPECT_EQ(r["schemas"][0]["encoding"].get<std::string>(), "omgidl");
  EXPECT_EQ(r["schemas"][0]["data"].get<std::string>(), base64(bytesOf(idl)));
  EXPECT_EQ(r["schemas"][1]["data"].get<std::string>(), base64(bytesOf(jsonschema)));
  ASSERT_EQ(r["channels"].size(), 2U);
  EXPECT_EQ(r["channels"][0]["topic"].get<std::string>(), "murmur/team/pose");
  EXPECT_EQ(r["channels"][0]["messageEncoding"].get<std::string>(), "cdr");
  EXPECT_EQ(r["channels"][0]["schemaId"].get<int>(), 1);
  EXPECT_EQ(r["channels"][0]["metadata"]["robot"].get<std::string>(), "1");
  EXPECT_EQ(r["channels"][1]["schemaId"].get<int>(), 2);
  // The stream: every message in order, its channel, sequence, times and bytes.
  ASSERT_EQ(r["messages"].size(), 50U);
  for (int i = 0; i < 50; ++i) {
    const nlohmann::json& m = r["messages"][static_cast<std::size_t>(i)];
    EXPECT_EQ(m["channel"].get<int>(), i % 2);
    EXPECT_EQ(m["sequence"].get<int>(), i / 2);
    EXPECT_EQ(m["logTime"].get<std::string>(), std::to_string(1'000'000ULL * i));
    EXPECT_EQ(m["publishTime"].get<std::string>(), std::to_string(1'000'000ULL * i + (i % 2 == 0 ? 5 : 0)));
    EXPECT_EQ(m["data"].get<std::string>(), base64(payloads[static_cast<std::size_t>(i)])) << i;
    // Decoded as Foxglove decodes them: CDR by the channel's IDL schema, JSON as JSON.
    EXPECT_DOUBLE_EQ(m["decoded"]["x"].get<double>(), i) << i;
    if (i % 2 == 0) EXPECT_DOUBLE_EQ(m["decoded"]["y"].get<double>(), -0.5 * i) << i;
  }
  EXPECT_EQ(r["records"].value("DataEnd", 0), 1);
  // Indexed: the summary's statistics and chunk indexes lead to the same messages.
  const nlohmann::json& x = r["indexed"];
  EXPECT_GE(x["chunks"].get<int>(), 3);
  EXPECT_EQ(r["records"].value("ChunkIndex", 0), x["chunks"].get<int>());
  EXPECT_EQ(x["messageCount"].get<std::string>(), "50");
  EXPECT_EQ(x["messageStartTime"].get<std::string>(), "0");
  EXPECT_EQ(x["messageEndTime"].get<std::string>(), std::to_string(49'000'000ULL));
  EXPECT_EQ(x["channelMessageCounts"]["0"].get<std::string>(), "25");
  EXPECT_EQ(x["channelMessageCounts"]["1"].get<std::string>(), "25");
  ASSERT_EQ(x["messages"].size(), 50U);
  for (std::size_t i = 0; i < 50; ++i) EXPECT_EQ(x["messages"][i]["data"].get<std::string>(), r["messages"][i]["data"].get<std::string>()) << i;
}

TEST(McapWriter, AnEmptyRecordingIsAValidFile) {
  std::ostringstream out;
  std::uint64_t size = 0;
  {
    McapWriter w(out, "murmur test");
    size = w.bytesWritten();
  }  // finished by the destructor
  const std::string s = out.str();
  EXPECT_GT(s.size(), size);
  EXPECT_EQ(s.substr(0, 5), "\x89MCAP");
  EXPECT_EQ(s.substr(s.size() - 8), std::string("\x89MCAP0\r\n", 8));
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "murmur_test_mcap_empty.mcap";
  std::ofstream(path, std::ios::binary) << s;
  const nlohmann::json r = testing::readMcapWithReference(path);
  ASSERT_FALSE(r.is_null());
  EXPECT_TRUE(r["messages"].empty());
  EXPECT_EQ(r["indexed"]["messageCount"].get<std::string>(), "0");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace murmur::recording
