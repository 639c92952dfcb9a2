#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>

#include "deploy/netns/command_runner.h"
#include "deploy/netns/netns_host.h"
#include "tests/network/netns_probe.h"

namespace murmur::testing {
namespace {

using netns::EmulationConfig;
using netns::LinkConfig;
using netns::NetnsHost;
using netns::Topology;

constexpr int kPort = 47000;
const std::string kDelayer = std::string(MURMUR_BINARY_DIR) + "/bin/murmur_link_delayer";

#define SKIP_WITHOUT_NETNS()                                                                         \
  do {                                                                                               \
    if (const auto reason = netnsUnavailable()) GTEST_SKIP() << "network namespaces unavailable: " << *reason; \
  } while (false)

bool exists(const std::string& ns) {
  const std::vector<std::string> all = netns::listNamespaces();
  return std::find(all.begin(), all.end(), ns) != all.end();
}

int countWithPrefix(const std::string& prefix) {
  int n = 0;
  for (const std::string& ns : netns::listNamespaces()) n += ns.rfind(prefix, 0) == 0;
  return n;
}

/// Two robots; robot 1's link is `link`, robot 2's is clean.
EmulationConfig withRobot1(const LinkConfig& link) {
  EmulationConfig emulation;
  emulation.mode = netns::NetworkMode::kNetns;
  emulation.links.push_back({1, link});
  return emulation;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[values.size() / 2];
}

TEST(NetnsLinks, SetUpAndTearDownLeaveNothingBehind) {
  SKIP_WITHOUT_NETNS();
  const std::string prefix = testPrefix() + "a";
  LinkConfig delayed;
  delayed.delay_ms = 10.0;
  {
    NetnsHost host(Topology(prefix, 3), withRobot1(delayed), kDelayer);
    host.up();
    for (const std::string& ns : host.topology().namespaces()) EXPECT_TRUE(exists(ns)) << ns;
    EXPECT_EQ(host.delayMechanism(), NetnsHost::netemAvailable(prefix + "p") ? "netem" : "userspace");
    // The robot's TEAM address lives in its namespace only, never in ours.
    const netns::CommandResult addr = netns::runCommand({"ip", "-n", host.topology().robotNamespace(2), "-4", "addr", "show", "team0"});
    EXPECT_NE(addr.output.find("10.77.2.2/24"), std::string::npos) << addr.output;
    EXPECT_EQ(netns::runCommand({"ip", "-4", "addr", "show"}).output.find("10.77."), std::string::npos);
    host.down();
  }
  EXPECT_EQ(countWithPrefix(prefix), 0);
  // Nothing of ours runs any more (the delayer was our child: reaped, not a zombie).
  EXPECT_EQ(netns::runCommand({"pgrep", "-f", "murmur_link_delayer --tap team0 --wire teamw --delay-ms 10.000000"}).output, "");

  // A failed set-up removes what it made: a second host with the same prefix fails on the
  // leftover namespace check without touching it, and cleanup removes leftovers by prefix.
  ASSERT_TRUE(netns::runCommand({"ip", "netns", "add", prefix + "-r1"}).ok());
  {
    NetnsHost clash(Topology(prefix, 2), withRobot1({}), kDelayer);
    EXPECT_THROW(clash.up(), netns::NetnsError);
  }
  EXPECT_TRUE(exists(prefix + "-r1"));
  const netns::CommandResult cleanup = netns::runCommand({MURMUR_SOURCE_DIR "/deploy/netns/cleanup", prefix});
  EXPECT_TRUE(cleanup.ok()) << cleanup.output;
  EXPECT_EQ(countWithPrefix(prefix), 0) << cleanup.output;
}

TEST(NetnsLinks, RateCapHoldsForAUdpStream) {
  SKIP_WITHOUT_NETNS();
  LinkConfig capped;
  capped.rate_bytes_per_s = 200'000;
  NetnsHost host(Topology(testPrefix() + "b", 2), withRobot1(capped), kDelayer);
  host.up();
  const int tx = udpSocketIn(host.topology().robotNamespace(1), Topology::robotTeamAddress(1), 0);
  const int rx = udpSocketIn(host.topology().robotNamespace(2), Topology::robotTeamAddress(2), kPort);
  ASSERT_GE(tx, 0);
  ASSERT_GE(rx, 0);
  // Offered: 1000 B every 2.5 ms = 400 kB/s for 1.5 s, twice the cap.
  constexpr int kPayload = 1000;
  const StreamResult r = runStream(tx, rx, Topology::robotTeamAddress(2), kPort, 600, kPayload, 2500, 0.3);
  close(tx);
  close(rx);
  ASSERT_GT(r.received, 10);
  // tbf counts Ethernet frames: payload + 8 UDP + 20 IP + 14 Ethernet.
  const double frame_rate = (r.received - 1) * (kPayload + 42.0) / (r.last_rx_s - r.first_rx_s);
  constexpr double kRateTolerance = 0.10;
  EXPECT_NEAR(frame_rate, 200'000.0, 200'000.0 * kRateTolerance);
  EXPECT_LT(r.received, r.sent);  // the excess was dropped, not queued without bound
}

TEST(NetnsLinks, LossMatchesTheConfiguredShare) {
  SKIP_WITHOUT_NETNS();
  LinkConfig lossy;
  lossy.loss_percent = 10.0;
  NetnsHost host(Topology(testPrefix() + "c", 2), withRobot1(lossy), kDelayer);
  host.up();
  const int tx = udpSocketIn(host.topology().robotNamespace(1), Topology::robotTeamAddress(1), 0);
  const int rx = udpSocketIn(host.topology().robotNamespace(2), Topology::robotTeamAddress(2), kPort);
  ASSERT_GE(tx, 0);
  ASSERT_GE(rx, 0);
  constexpr int kPackets = 4000;
  const StreamResult r = runStream(tx, rx, Topology::robotTeamAddress(2), kPort, kPackets, 200, 100, 0.3);
  close(tx);
  close(rx);
  // Binomial: sd of the delivered share is sqrt(0.1 * 0.9 / 4000) = 0.0047; 4 sd.
  constexpr double kShareTolerance = 0.019;
  EXPECT_NEAR(static_cast<double>(r.received) / kPackets, 0.90, kShareTolerance);
  // Every missing datagram is one the loss rule dropped (ARP and the like may add a few).
  const std::uint64_t drops = host.lossDrops(1).value_or(0);
  EXPECT_GE(drops, static_cast<std::uint64_t>(kPackets - r.received))
      << netns::runCommand(Topology::inNamespace(host.topology().robotNamespace(1), {"nft", "list", "ruleset"})).output;
  EXPECT_LE(drops, static_cast<std::uint64_t>(kPackets - r.received) + 5);
}

TEST(NetnsLinks, DelayAndJitterMatchTheConfiguredOnes) {
  SKIP_WITHOUT_NETNS();
  LinkConfig delayed;
  delayed.delay_ms = 50.0;
  delayed.jitter_ms = 5.0;
  NetnsHost host(Topology(testPrefix() + "d", 2), withRobot1(delayed), kDelayer);
  host.up();
  const int tx = udpSocketIn(host.topology().robotNamespace(1), Topology::robotTeamAddress(1), 0);
  const int rx = udpSocketIn(host.topology().robotNamespace(2), Topology::robotTeamAddress(2), kPort);
  const int back = udpSocketIn(host.topology().robotNamespace(1), Topology::robotTeamAddress(1), kPort + 1);
  ASSERT_GE(tx, 0);
  ASSERT_GE(rx, 0);
  ASSERT_GE(back, 0);
  // Warm-up: the first datagram waits for ARP, whose request and reply are delayed too.
  runStream(tx, rx, Topology::robotTeamAddress(2), kPort, 5, 100, 20000, 0.2);
  const StreamResult r = runStream(tx, rx, Topology::robotTeamAddress(2), kPort, 300, 100, 3000, 0.3);
  ASSERT_EQ(r.received, r.sent);
  // Scheduling on a shared machine adds a little on top; nothing arrives early.
  constexpr double kMedianToleranceMs = 4.0;
  constexpr double kLateSlackMs = 40.0;  // a loaded 2-core CI machine delays the delayer's wake-ups
  EXPECT_NEAR(median(r.latency_ms), 50.0, kMedianToleranceMs);
  EXPECT_GE(*std::min_element(r.latency_ms.begin(), r.latency_ms.end()), 45.0 - 0.5);
  EXPECT_LE(*std::max_element(r.latency_ms.begin(), r.latency_ms.end()), 55.0 + kLateSlackMs);
  // Jitter spreads the arrivals: uniform +-5 ms has an interquartile range of 5 ms.
  std::vector<double> sorted = r.latency_ms;
  std::sort(sorted.begin(), sorted.end());
  const double iqr = sorted[sorted.size() * 3 / 4] - sorted[sorted.size() / 4];
  EXPECT_NEAR(iqr, 5.0, 2.5);
  // Robot 2's link is clean: the way back is not delayed.
  const int tx2 = udpSocketIn(host.topology().robotNamespace(2), Topology::robotTeamAddress(2), 0);
  ASSERT_GE(tx2, 0);
  const StreamResult b = runStream(tx2, back, Topology::robotTeamAddress(1), kPort + 1, 50, 100, 2000, 0.2);
  EXPECT_EQ(b.received, b.sent) << netns::runCommand({"ip", "-n", host.topology().robotNamespace(1), "-s", "link"}).output
                                << netns::runCommand({"ip", "-n", host.topology().robotNamespace(2), "neigh"}).output
                                << netns::runCommand({"ip", "-n", host.topology().robotNamespace(1), "addr"}).output;
  EXPECT_LT(median(b.latency_ms), 5.0);
  for (int fd : {tx, rx, back, tx2}) close(fd);
}

TEST(NetnsLinks, PartitionBlocksBothWaysAndHealRestores) {
  SKIP_WITHOUT_NETNS();
  NetnsHost host(Topology(testPrefix() + "e", 2), withRobot1({}), kDelayer);
  host.up();
  const std::string r1 = host.topology().robotNamespace(1), r2 = host.topology().robotNamespace(2);
  const int a_tx = udpSocketIn(r1, Topology::robotTeamAddress(1), 0), a_rx = udpSocketIn(r1, Topology::robotTeamAddress(1), kPort);
  const int b_tx = udpSocketIn(r2, Topology::robotTeamAddress(2), 0), b_rx = udpSocketIn(r2, Topology::robotTeamAddress(2), kPort);
  ASSERT_TRUE(a_tx >= 0 && a_rx >= 0 && b_tx >= 0 && b_rx >= 0);
  host.partition(1, true);
  EXPECT_EQ(runStream(a_tx, b_rx, Topology::robotTeamAddress(2), kPort, 50, 100, 1000, 0.2).received, 0);
  EXPECT_EQ(runStream(b_tx, a_rx, Topology::robotTeamAddress(1), kPort, 50, 100, 1000, 0.2).received, 0);
  // SIM is not part of the partition: world_sim still reaches the robot.
  const int s_tx = udpSocketIn(host.topology().hostNamespace(), Topology::hostSimAddress(), 0);
  const int s_rx = udpSocketIn(r1, Topology::robotSimAddress(1), kPort);
  EXPECT_EQ(runStream(s_tx, s_rx, Topology::robotSimAddress(1), kPort, 50, 100, 1000, 0.2).received, 50);
  host.partition(1, false);
  EXPECT_EQ(runStream(a_tx, b_rx, Topology::robotTeamAddress(2), kPort, 50, 100, 1000, 0.2).received, 50);
  EXPECT_EQ(runStream(b_tx, a_rx, Topology::robotTeamAddress(1), kPort, 50, 100, 1000, 0.2).received, 50);
  for (int fd : {a_tx, a_rx, b_tx, b_rx, s_tx, s_rx}) close(fd);
}

}  // namespace
}  // namespace murmur::testing
