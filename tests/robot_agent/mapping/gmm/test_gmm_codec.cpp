#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "robot_agent/mapping/gmm/gmm_codec.h"
#include "robot_agent/mapping/gmm/gmm_file.h"
#include "tests/robot_agent/mapping/gmm/random_components.h"

namespace murmur::mapping {
namespace {

void expectBitEqual(const GaussianComponent& a, const GaussianComponent& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.support, b.support);
  EXPECT_EQ(a.origin_W, b.origin_W);
  EXPECT_EQ(a.mean_W, b.mean_W);
  EXPECT_EQ(a.covariance, b.covariance);
  EXPECT_EQ(a.in_range, b.in_range);
}

TEST(GmmCodec, RoundTripIsExact) {
  const auto cs = test::randomComponents(200, 20.0F, 11);
  const auto bytes = gmm_codec::encode(cs);
  ASSERT_EQ(bytes.size(), gmm_codec::encodedBytes(cs.size()));
  EXPECT_EQ(bytes[0], 'M');
  const auto decoded = gmm_codec::decode(bytes);
  ASSERT_TRUE(decoded.ok()) << decoded.message;
  ASSERT_EQ(decoded.components.size(), cs.size());
  for (std::size_t i = 0; i < cs.size(); ++i) expectBitEqual(cs[i], decoded.components[i]);
  EXPECT_TRUE(gmm_codec::decode(gmm_codec::encode({})).ok());
  // CRC-32 check value of the IEEE polynomial.
  const std::string check = "123456789";
  EXPECT_EQ(gmm_codec::crc32({reinterpret_cast<const std::uint8_t*>(check.data()), check.size()}), 0xCBF43926U);
}

TEST(GmmCodec, CorruptOrTruncatedBuffersAreRejected) {
  const auto cs = test::randomComponents(5, 2.0F, 12);
  const auto bytes = gmm_codec::encode(cs);
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const auto r = gmm_codec::decode(std::span<const std::uint8_t>(bytes.data(), n));
    ASSERT_FALSE(r.ok()) << n;
    EXPECT_FALSE(r.message.empty());
    EXPECT_TRUE(r.components.empty());
  }
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    auto bad = bytes;
    bad[i] ^= 0x5A;
    const auto r = gmm_codec::decode(bad);
    EXPECT_FALSE(r.ok()) << "flipped byte " << i;
  }
  auto longer = bytes;
  longer.push_back(0);
  EXPECT_EQ(gmm_codec::decode(longer).status, gmm_codec::DecodeStatus::kTrailingBytes);
  auto version = bytes;
  version[4] = 2;
  EXPECT_EQ(gmm_codec::decode(version).status, gmm_codec::DecodeStatus::kUnsupportedVersion);
  auto huge = bytes;
  for (int i = 8; i < 16; ++i) huge[static_cast<std::size_t>(i)] = 0xFF;
  EXPECT_EQ(gmm_codec::decode(huge).status, gmm_codec::DecodeStatus::kTruncated);
  // A valid checksum over an invalid record (negative variance) is still rejected.
  std::vector<GaussianComponent> one{cs[0]};
  one[0].covariance(0, 0) = -1.0F;
  EXPECT_EQ(gmm_codec::decode(gmm_codec::encode(one)).status, gmm_codec::DecodeStatus::kInvalidComponent);
}

TEST(GmmFile, SaveLoadAndPly) {
  GmmStore store;
  for (const auto& c : test::randomComponents(50, 5.0F, 13)) ASSERT_EQ(store.insert(c), GmmStore::Status::kOk);
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/murmur_gmm_test.bin";
  ASSERT_TRUE(GmmFile::save(path, store).ok);
  GmmStore loaded;
  const auto r = GmmFile::load(path, loaded);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_EQ(loaded.size(), store.size());
  for (const auto* e : store.all()) expectBitEqual(e->component, loaded.find(e->component.id)->component);
  // Loading again collides on every id: rejected, store unchanged.
  EXPECT_FALSE(GmmFile::load(path, loaded).ok);
  EXPECT_EQ(loaded.size(), store.size());
  // Truncate the file: clear error.
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 3);
  GmmStore empty;
  const auto t = GmmFile::load(path, empty);
  EXPECT_FALSE(t.ok);
  EXPECT_NE(t.message.find("truncated"), std::string::npos) << t.message;
  EXPECT_EQ(empty.size(), 0U);
  EXPECT_FALSE(GmmFile::load(dir + "/does_not_exist.bin", empty).ok);

  const std::string ply = dir + "/murmur_gmm_test.ply";
  ASSERT_TRUE(GmmFile::writePly(ply, store).ok);
  std::string all(static_cast<std::size_t>(std::filesystem::file_size(ply)), '\0');
  std::ifstream f(ply, std::ios::binary);
  f.read(all.data(), static_cast<std::streamsize>(all.size()));
  EXPECT_EQ(all.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0U);
  const std::size_t header_end = all.find("end_header\n");
  ASSERT_NE(header_end, std::string::npos);
  const std::size_t vertex_bytes = 16 * 4 + 1;
  EXPECT_EQ(all.size() - header_end - 11, store.size() * vertex_bytes);
  std::remove(path.c_str());
  std::remove(ply.c_str());
}

}  // namespace
}  // namespace murmur::mapping
