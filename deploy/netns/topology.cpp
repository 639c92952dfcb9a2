#include "deploy/netns/topology.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace murmur::netns {
namespace {

std::vector<std::string> ipIn(const std::string& ns, std::vector<std::string> args) {
  args.insert(args.begin(), {"ip", "-n", ns});
  return args;
}

std::string number(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", value);
  return buf;
}

}  // namespace

Topology::Topology(std::string prefix, int robots) : prefix_(std::move(prefix)), robots_(robots) {
  assert(validPrefix(prefix_));
  assert(robots_ >= 1 && robots_ <= 250);
}

std::string Topology::hostNamespace() const { return prefix_ + "-host"; }
std::string Topology::robotNamespace(int robot) const { return prefix_ + "-r" + std::to_string(robot); }

std::vector<std::string> Topology::namespaces() const {
  std::vector<std::string> out;
  for (int id = 1; id <= robots_; ++id) out.push_back(robotNamespace(id));
  out.push_back(hostNamespace());
  return out;
}

std::string Topology::robotSimAddress(int robot) { return "10.77.1." + std::to_string(robot); }
std::string Topology::robotTeamAddress(int robot) { return "10.77.2." + std::to_string(robot); }

std::vector<std::string> Topology::teamAddresses() const {
  std::vector<std::string> out;
  for (int id = 1; id <= robots_; ++id) out.push_back(robotTeamAddress(id));
  out.push_back(hostTeamAddress());
  return out;
}

std::vector<std::string> Topology::simAddresses() const {
  std::vector<std::string> out;
  for (int id = 1; id <= robots_; ++id) out.push_back(robotSimAddress(id));
  out.push_back(hostSimAddress());
  return out;
}

std::vector<std::string> Topology::inNamespace(const std::string& ns, const std::vector<std::string>& argv) {
  std::vector<std::string> out{"ip", "netns", "exec", ns};
  out.insert(out.end(), argv.begin(), argv.end());
  return out;
}

std::vector<Command> Topology::setupCommands(const std::vector<int>& tap_robots) const {
  const std::string host = hostNamespace();
  std::vector<Command> cmds;
  cmds.push_back({{"ip", "netns", "add", host}});
  cmds.push_back({ipIn(host, {"link", "set", "lo", "up"})});
  // Snooping off: the bridges flood multicast (SPDP announcements) to every port.
  for (const auto& [bridge, address] : {std::pair<std::string, std::string>{"simbr", hostSimAddress()}, {"teambr", hostTeamAddress()}}) {
    cmds.push_back({ipIn(host, {"link", "add", bridge, "type", "bridge", "mcast_snooping", "0"})});
    cmds.push_back({ipIn(host, {"addr", "add", address + "/24", "dev", bridge})});
    cmds.push_back({ipIn(host, {"link", "set", bridge, "up"})});
  }
  for (int id = 1; id <= robots_; ++id) {
    const std::string ns = robotNamespace(id);
    std::string s = "s", t = "t";  // (appended, not "s" + ...: GCC 12 warns falsely on that)
    s += std::to_string(id);
    t += std::to_string(id);
    const bool tap = std::find(tap_robots.begin(), tap_robots.end(), id) != tap_robots.end();
    cmds.push_back({{"ip", "netns", "add", ns}});
    cmds.push_back({ipIn(ns, {"link", "set", "lo", "up"})});
    cmds.push_back({ipIn(host, {"link", "add", s, "type", "veth", "peer", "name", "sim0", "netns", ns})});
    cmds.push_back({ipIn(host, {"link", "set", s, "master", "simbr", "up"})});
    cmds.push_back({ipIn(ns, {"addr", "add", robotSimAddress(id) + "/24", "dev", "sim0"})});
    cmds.push_back({ipIn(ns, {"link", "set", "sim0", "up"})});
    cmds.push_back({ipIn(host, {"link", "add", t, "type", "veth", "peer", "name", tap ? kTeamWire : kTeamInterface, "netns", ns})});
    cmds.push_back({ipIn(host, {"link", "set", t, "master", "teambr", "up"})});
    if (tap) {
      cmds.push_back({ipIn(ns, {"link", "set", kTeamWire, "promisc", "on", "up"})});
      cmds.push_back({ipIn(ns, {"tuntap", "add", "dev", kTeamInterface, "mode", "tap"})});
      // The kernel must not take frames from the wire itself (it would answer ARP for the
      // tap's address with the wire's MAC and bypass the delay): drop them at ingress, which
      // runs after the delayer's packet socket got its copy.
      std::string wire_rule = "add table netdev murmurwire; add chain netdev murmurwire in { type filter hook ingress device ";
      wire_rule.append(kTeamWire).append(" priority 0; policy drop; }");
      cmds.push_back({inNamespace(ns, {"nft", wire_rule})});
    }
    cmds.push_back({ipIn(ns, {"addr", "add", robotTeamAddress(id) + "/24", "dev", kTeamInterface})});
    cmds.push_back({ipIn(ns, {"link", "set", kTeamInterface, "up"})});
    // nftables: loss on the way out, and the two chains a partition fills.
    cmds.push_back({inNamespace(ns, {"nft", "add table inet murmur; "
                                            "add chain inet murmur egress { type filter hook output priority 0; policy accept; }; "
                                            "add chain inet murmur cut_out { type filter hook output priority -10; policy accept; }; "
                                            "add chain inet murmur cut_in { type filter hook input priority -10; policy accept; }"})});
  }
  return cmds;
}

std::int64_t tbfBurstBytes(std::int64_t rate_bytes_per_s) { return std::max<std::int64_t>(3028, rate_bytes_per_s / 50); }

std::vector<Command> Topology::impairCommands(int robot, const LinkConfig& link, bool use_netem, double rate_queue_ms) const {
  const std::string ns = robotNamespace(robot);
  std::vector<Command> cmds;
  if (link.loss_percent > 0.0) {
    // numgen draws 0..9999 per packet: 0.01 % resolution.
    const long threshold = std::lround(link.loss_percent * 100.0);
    std::string rule = "add rule inet murmur egress oifname ";
    rule.append(kTeamInterface).append(" numgen random mod 10000 < ").append(std::to_string(threshold)).append(" counter drop");
    cmds.push_back({inNamespace(ns, {"nft", rule})});
  }
  std::vector<std::string> tc{"tc", "qdisc", "replace", "dev", kTeamInterface};
  const bool netem = use_netem && link.delays();
  if (netem) {
    std::vector<std::string> args = tc;
    args.insert(args.end(), {"root", "handle", "1:", "netem", "delay", number(link.delay_ms) + "ms"});
    if (link.jitter_ms > 0.0) args.insert(args.end(), {number(link.jitter_ms) + "ms", "distribution", "uniform"});
    args.insert(args.end(), {"limit", "100000"});
    cmds.push_back({inNamespace(ns, args)});
  }
  if (link.rate_bytes_per_s > 0) {
    std::vector<std::string> args = tc;
    if (netem) args.insert(args.end(), {"parent", "1:1", "handle", "10:"});
    else args.push_back("root");
    args.insert(args.end(), {"tbf", "rate", std::to_string(link.rate_bytes_per_s * 8) + "bit", "burst",
                             std::to_string(tbfBurstBytes(link.rate_bytes_per_s)), "latency", number(rate_queue_ms) + "ms"});
    cmds.push_back({inNamespace(ns, args)});
  }
  return cmds;
}

std::vector<Command> Topology::partitionCommands(int robot, bool cut) const {
  const std::string ns = robotNamespace(robot);
  std::string script = "flush chain inet murmur cut_out; flush chain inet murmur cut_in";
  if (cut) {
    script.append("; add rule inet murmur cut_out oifname ").append(kTeamInterface).append(" counter drop");
    script.append("; add rule inet murmur cut_in iifname ").append(kTeamInterface).append(" counter drop");
  }
  return {{inNamespace(ns, {"nft", script})}};
}

}  // namespace murmur::netns
