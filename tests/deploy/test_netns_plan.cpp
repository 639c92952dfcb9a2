#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "deploy/netns/delay_line.h"
#include "deploy/netns/emulation_config.h"
#include "deploy/netns/frame_checksum.h"
#include "deploy/netns/topology.h"

namespace murmur::netns {
namespace {

bool contains(const std::vector<Command>& cmds, const std::string& needle) {
  for (const Command& c : cmds)
    for (const std::string& a : c.argv)
      if (a.find(needle) != std::string::npos) return true;
  return false;
}

TEST(NetnsTopology, EveryCommandStaysInsideTheRunsNamespaces) {
  const Topology t("mmx", 3);
  EXPECT_EQ(t.namespaces(), (std::vector<std::string>{"mmx-r1", "mmx-r2", "mmx-r3", "mmx-host"}));
  EXPECT_EQ(t.teamAddresses(), (std::vector<std::string>{"10.77.2.1", "10.77.2.2", "10.77.2.3", "10.77.2.254"}));
  for (const Command& c : t.setupCommands({2})) {
    ASSERT_GE(c.argv.size(), 3u);
    // Either `ip netns add <ours>`, `ip -n <ours> ...` or `ip netns exec <ours> ...`.
    const std::string& ns = c.argv[1] == "-n" ? c.argv[2] : c.argv[3];
    EXPECT_EQ(ns.rfind("mmx-", 0), 0u) << c.argv[1] << " " << ns;
  }
  // Only robot 2 gets a tap (driven by the delayer), its wire end is kept from the kernel.
  const std::vector<Command> setup = t.setupCommands({2});
  EXPECT_TRUE(contains(setup, "tuntap"));
  EXPECT_TRUE(contains(setup, "murmurwire"));
  EXPECT_FALSE(contains(t.setupCommands({}), "tuntap"));
}

TEST(NetnsTopology, ImpairmentsMapToNftablesAndTc) {
  const Topology t("mmx", 2);
  LinkConfig link;
  link.loss_percent = 12.5;
  link.delay_ms = 50.0;
  link.jitter_ms = 5.0;
  link.rate_bytes_per_s = 20000;
  const std::vector<Command> userspace = t.impairCommands(1, link, false, 200.0);
  EXPECT_TRUE(contains(userspace, "numgen random mod 10000 < 1250"));
  EXPECT_TRUE(contains(userspace, "160000bit"));  // tc rates in bits
  EXPECT_FALSE(contains(userspace, "netem"));
  const std::vector<Command> netem = t.impairCommands(1, link, true, 200.0);
  EXPECT_TRUE(contains(netem, "netem"));
  EXPECT_TRUE(contains(netem, "1:1"));  // tbf below netem
  EXPECT_TRUE(t.impairCommands(1, LinkConfig{}, true, 200.0).empty());
  EXPECT_TRUE(contains(t.partitionCommands(2, true), "cut_in iifname team0 counter drop"));
  EXPECT_FALSE(contains(t.partitionCommands(2, false), "drop"));
}

TEST(NetnsConfig, ValidationNamesTheBadKeys) {
  EmulationConfig e;
  e.prefix = "Bad-Prefix";
  e.link.jitter_ms = 5.0;  // more than the 0 ms delay
  e.links = {{2, {}}, {2, {}}};
  config::Issues issues;
  e.validate(issues);
  e.link.validate(issues);
  std::vector<std::string> keys;
  for (const auto& i : issues.all()) keys.push_back(i.key);
  EXPECT_NE(std::find(keys.begin(), keys.end(), "prefix"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "jitter_ms"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "links[1].robot"), keys.end());
  EXPECT_EQ(&e.linkOf(2), &e.links[0].link);
  EXPECT_EQ(&e.linkOf(3), &e.link);
  EXPECT_TRUE(validPrefix("murmur12345"));
  EXPECT_FALSE(validPrefix("1abc"));
}

TEST(DelayLine, ReleasesEachPacketAtArrivalPlusItsDrawnDelay) {
  DelayLine::Config config;
  config.delay_ms = 50.0;
  config.jitter_ms = 5.0;
  config.seed = 7;
  DelayLine line(config);
  // Oracle: the same draws, sorted by release time (ties by arrival).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> spread(-5.0, 5.0);
  std::vector<std::pair<double, int>> expected;
  for (int i = 0; i < 500; ++i) {
    const double t = i * 0.001;
    ASSERT_EQ(line.push({static_cast<std::uint8_t>(i & 0xFF), static_cast<std::uint8_t>(i >> 8)}, t), DelayLine::PushStatus::kQueued);
    expected.push_back({t + (50.0 + spread(rng)) * 1e-3, i});
  }
  std::sort(expected.begin(), expected.end());
  std::vector<int> order;
  for (double now = 0.0; now < 1.0; now += 0.0005)
    for (const auto& packet : line.popDue(now)) {
      const int id = packet[0] | packet[1] << 8;
      order.push_back(id);
      // Released no earlier than due, and within one polling step after.
      const auto it = std::find_if(expected.begin(), expected.end(), [&](const auto& e) { return e.second == id; });
      EXPECT_LE(it->first, now + 1e-12);
      EXPECT_GT(it->first, now - 0.0005 - 1e-12);
    }
  ASSERT_EQ(order.size(), expected.size());
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], expected[i].second);
  EXPECT_EQ(line.packets(), 0u);
  EXPECT_EQ(line.bytes(), 0u);
}

TEST(DelayLine, AFullLineDropsTheNewPacket) {
  DelayLine::Config config;
  config.delay_ms = 10.0;
  config.max_packets = 3;
  DelayLine line(config);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(line.push({1}, 0.0), DelayLine::PushStatus::kQueued);
  EXPECT_EQ(line.push({1}, 0.0), DelayLine::PushStatus::kDroppedFull);
  EXPECT_EQ(line.stats().dropped_full, 1u);
  EXPECT_TRUE(line.popDue(0.009).empty());
  EXPECT_EQ(line.popDue(0.010).size(), 3u);
}

TEST(FrameChecksum, CompletedUdpChecksumVerifies) {
  // Ethernet + IPv4 (10.77.2.2 -> 10.77.2.1) + UDP with a 5 byte payload and a bogus checksum.
  std::vector<std::uint8_t> frame(14 + 20 + 8 + 5, 0);
  frame[12] = 0x08;
  std::uint8_t* ip = frame.data() + 14;
  ip[0] = 0x45;
  ip[3] = 33;  // total length
  ip[8] = 64;
  ip[9] = 17;
  const std::uint8_t src[4] = {10, 77, 2, 2}, dst[4] = {10, 77, 2, 1};
  std::copy(src, src + 4, ip + 12);
  std::copy(dst, dst + 4, ip + 16);
  std::uint8_t* udp = ip + 20;
  udp[1] = 0x50;
  udp[3] = 0x51;
  udp[5] = 13;
  udp[6] = 0x12;
  udp[7] = 0x34;
  for (int i = 0; i < 5; ++i) udp[8 + i] = static_cast<std::uint8_t>('a' + i);
  ASSERT_TRUE(completeL4Checksum(frame.data(), frame.size()));
  // Receiver's check: pseudo header + segment sums to 0xFFFF.
  const std::uint32_t pseudo = onesComplementSum(ip + 12, 8, 0) + 17u + 13u;
  EXPECT_EQ(onesComplementSum(udp, 13, pseudo), 0xFFFF);
  // Fragments and non-IPv4 frames are left alone.
  ip[6] = 0x20;  // more fragments
  const std::vector<std::uint8_t> before = frame;
  EXPECT_FALSE(completeL4Checksum(frame.data(), frame.size()));
  EXPECT_EQ(frame, before);
}

}  // namespace
}  // namespace murmur::netns
