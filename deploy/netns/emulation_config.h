#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/config/config_issues.h"

namespace murmur::netns {

/// Where the processes of a run live: all in the caller's network namespace, or one
/// namespace per robot plus one for world_sim and the monitor.
enum class NetworkMode { kHost, kNetns };

constexpr std::array<std::pair<NetworkMode, const char*>, 2> enumNames(NetworkMode) {
  return {{{NetworkMode::kHost, "host"}, {NetworkMode::kNetns, "netns"}}};
}

/// How delay and jitter are applied: netem when the kernel has it, else the user-space
/// delayer (murmur_link_delayer); `auto` picks netem when present.
enum class DelayMechanism { kAuto, kNetem, kUserspace };

constexpr std::array<std::pair<DelayMechanism, const char*>, 3> enumNames(DelayMechanism) {
  return {{{DelayMechanism::kAuto, "auto"}, {DelayMechanism::kNetem, "netem"}, {DelayMechanism::kUserspace, "userspace"}}};
}

/// Impairment of one robot's TEAM link, applied to what the robot sends.
struct LinkConfig {
  double loss_percent = 0.0;           ///< share of outgoing TEAM packets dropped at random, percent
  double delay_ms = 0.0;               ///< one-way delay added to outgoing TEAM packets
  double jitter_ms = 0.0;              ///< uniform spread of the delay: delay_ms +- jitter_ms
  std::int64_t rate_bytes_per_s = 0;   ///< token-bucket cap of outgoing TEAM bytes (IP packets), 0 = none

  template <class V>
  void visitFields(V& v) {
    v("loss_percent", loss_percent);
    v("delay_ms", delay_ms);
    v("jitter_ms", jitter_ms);
    v("rate_bytes_per_s", rate_bytes_per_s);
  }
  void validate(config::Issues& issues) const;
  bool delays() const { return delay_ms > 0.0 || jitter_ms > 0.0; }
};

/// A per-robot replacement of the default link.
struct RobotLinkConfig {
  int robot = 1;    ///< robot id
  LinkConfig link;  ///< its link (replaces `link` of the network section entirely)

  template <class V>
  void visitFields(V& v) {
    v("robot", robot);
    v("link", link);
  }
  void validate(config::Issues& issues) const { issues.check(robot >= 1, "robot", "must be >= 1"); }
};

/// A scheduled cut of one robot's TEAM link (both directions), healed after duration_s.
struct PartitionWindow {
  int robot = 1;           ///< robot id
  double start_s = 0.0;    ///< wall seconds after the processes were started
  double duration_s = 0.0; ///< wall seconds until the heal

  template <class V>
  void visitFields(V& v) {
    v("robot", robot);
    v("start_s", start_s);
    v("duration_s", duration_s);
  }
  void validate(config::Issues& issues) const {
    issues.check(robot >= 1, "robot", "must be >= 1");
    issues.check(start_s >= 0.0, "start_s", "must be >= 0");
    issues.check(duration_s > 0.0, "duration_s", "must be > 0");
  }
};

/// The `launch.network` section: the emulated network of a run (docs/network.md).
struct EmulationConfig {
  NetworkMode mode = NetworkMode::kHost;
  std::string prefix;                      ///< namespace name prefix ("" = "murmur<launcher pid>")
  DelayMechanism delay_mechanism = DelayMechanism::kAuto;
  LinkConfig link;                         ///< every robot's TEAM link unless listed in `links`
  std::vector<RobotLinkConfig> links;      ///< per-robot replacements
  std::vector<PartitionWindow> partitions; ///< scheduled partitions
  double rate_queue_ms = 200.0;            ///< tbf queue: packets waiting longer than this are dropped
  /// DDS participants per domain in one namespace (dds.max_participants_per_host in netns
  /// mode): unicast discovery announces to this many ports per peer, every lease/4.
  int participants_per_namespace = 2;
  /// dds.team.data_multicast in netns mode: user data reaches every TEAM reader in one datagram.
  std::string team_data_multicast = "239.255.77.1";
  /// On the host (mode host, TEAM on loopback, dds.team.data_multicast unset): use
  /// team_data_multicast on loopback too when a probe at start shows it is delivered there.
  bool loopback_data_multicast = true;
  /// List every TEAM address as a unicast initial peer (SPDP to each, 7 datagrams per
  /// announcement with 3 robots). false: multicast discovery only, which the TEAM bridge floods
  /// to every namespace (1 datagram per announcement; docs/network.md, "Discovery cost").
  bool team_initial_peers = false;
  /// DDS-Security on the TEAM domain (docs/security.md): on by default in namespace mode, the
  /// deployed configuration; false is the one switch that turns it off for debugging.
  bool secure = true;
  /// The team's PKI (deploy/security/make-certs output; made or completed at start, idempotent);
  /// "" = <run folder>/pki.
  std::string certs_dir;

  template <class V>
  void visitFields(V& v) {
    v("mode", mode);
    v("prefix", prefix);
    v("delay_mechanism", delay_mechanism);
    v("link", link);
    v("links", links);
    v("partitions", partitions);
    v("rate_queue_ms", rate_queue_ms);
    v("participants_per_namespace", participants_per_namespace);
    v("team_data_multicast", team_data_multicast);
    v("loopback_data_multicast", loopback_data_multicast);
    v("team_initial_peers", team_initial_peers);
    v("secure", secure);
    v("certs_dir", certs_dir);
  }
  void validate(config::Issues& issues) const;
  /// The link of robot `robot` (its entry in `links`, else `link`).
  const LinkConfig& linkOf(int robot) const;
};

/// True if `prefix` is usable in namespace names: 1..12 of [a-z0-9], starting with a letter.
bool validPrefix(const std::string& prefix);

}  // namespace murmur::netns
