#include <gtest/gtest.h>

#include <cstring>

#include "robot_agent/sharing/store_checkpoint.h"
#include "robot_agent/sharing/store_digest.h"
#include "tests/robot_agent/mapping/gmm/random_components.h"

namespace murmur::sharing {
namespace {

Checkpoint sample() {
  Checkpoint cp;
  cp.robot = 2;
  cp.incarnation = 3;
  cp.stamp_ns = 123456789;
  cp.components = mapping::test::randomComponents(200, 10.0F, 7);
  for (std::size_t i = 0; i < cp.components.size(); ++i)
    cp.contributions.push_back({cp.components[i].id, static_cast<std::uint16_t>(1 + i % 3), 1.5F * static_cast<float>(i)});
  return cp;
}

StoreDigest digestOf(const Checkpoint& cp) {
  StoreDigest d;
  for (const auto& c : cp.components) d.add(c);
  for (const auto& k : cp.contributions) d.addHash(StoreDigest::contributionHash(k.id, k.robot, k.value));
  return d;
}

TEST(StoreCheckpoint, RoundTripIsBitExact) {
  const Checkpoint cp = sample();
  const std::string bytes = StoreCheckpoint::encode(cp);
  EXPECT_EQ(bytes.size(), 40U + cp.components.size() * StoreCheckpoint::kComponentBytes +
                              cp.contributions.size() * StoreCheckpoint::kContributionBytes);
  const StoreCheckpoint::Decoded d = StoreCheckpoint::decode(bytes);
  ASSERT_EQ(d.status, StoreCheckpoint::Status::kOk) << d.message;
  EXPECT_EQ(d.checkpoint.robot, 2);
  EXPECT_EQ(d.checkpoint.incarnation, 3);
  EXPECT_EQ(d.checkpoint.stamp_ns, 123456789U);
  ASSERT_EQ(d.checkpoint.components.size(), cp.components.size());
  EXPECT_TRUE(digestOf(d.checkpoint) == digestOf(cp));
}

TEST(StoreCheckpoint, EveryTruncationIsReportedNeverCrashes) {
  const std::string bytes = StoreCheckpoint::encode(sample());
  for (std::size_t len = 0; len < bytes.size(); len += 7) {
    const StoreCheckpoint::Decoded d = StoreCheckpoint::decode(std::string_view(bytes).substr(0, len));
    EXPECT_NE(d.status, StoreCheckpoint::Status::kOk) << len;
    EXPECT_TRUE(d.checkpoint.components.empty());
    EXPECT_FALSE(d.message.empty());
  }
  EXPECT_EQ(StoreCheckpoint::decode(std::string_view(bytes).substr(0, bytes.size() - 1)).status,
            StoreCheckpoint::Status::kTruncated);
}

TEST(StoreCheckpoint, CorruptionIsDetected) {
  const std::string bytes = StoreCheckpoint::encode(sample());
  for (std::size_t pos : {40UL, 100UL, bytes.size() / 2, bytes.size() - 9, bytes.size() - 1}) {
    std::string bad = bytes;
    bad[pos] = static_cast<char>(bad[pos] ^ 0x10);
    EXPECT_EQ(StoreCheckpoint::decode(bad).status, StoreCheckpoint::Status::kBadChecksum) << pos;
  }
  std::string magic = bytes;
  magic[0] = 'X';
  EXPECT_EQ(StoreCheckpoint::decode(magic).status, StoreCheckpoint::Status::kBadMagic);
  std::string version = bytes;
  version[8] = 9;
  EXPECT_EQ(StoreCheckpoint::decode(version).status, StoreCheckpoint::Status::kBadVersion);
  EXPECT_EQ(StoreCheckpoint::decode(bytes + "x").status, StoreCheckpoint::Status::kBadChecksum);
  // A count field blown up to claim 4 G components is a truncation, not an allocation.
  std::string count = bytes;
  std::memset(&count[24], 0xff, 4);
  EXPECT_EQ(StoreCheckpoint::decode(count).status, StoreCheckpoint::Status::kTruncated);
}

TEST(StoreCheckpoint, EmptyStoreRoundTrips) {
  Checkpoint cp;
  cp.robot = 1;
  cp.incarnation = 1;
  const StoreCheckpoint::Decoded d = StoreCheckpoint::decode(StoreCheckpoint::encode(cp));
  ASSERT_EQ(d.status, StoreCheckpoint::Status::kOk);
  EXPECT_TRUE(d.checkpoint.components.empty());
  EXPECT_TRUE(d.checkpoint.contributions.empty());
}

}  // namespace
}  // namespace murmur::sharing
