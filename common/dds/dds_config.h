#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/config/config_issues.h"

namespace murmur::dds {

/// SIM domain transport: shared memory for data, UDP for discovery on these addresses.
struct SimTransportConfig {
  /// Local IPv4 addresses SIM discovery may use: loopback on one host, the SIM bridge address
  /// in a network namespace (deploy/netns).
  std::vector<std::string> interfaces{"127.0.0.1"};
  /// Unicast discovery peers ("a.b.c.d" or "a.b.c.d:port"): every SIM participant's address.
  std::vector<std::string> initial_peers{"127.0.0.1"};

  template <class V>
  void visitFields(V& v) {
    v("interfaces", interfaces);
    v("initial_peers", initial_peers);
  }
  void validate(config::Issues& issues) const;
};

/// TEAM domain transport: the (bandwidth-limited) radio network between robots.
struct TeamTransportConfig {
  /// Local IPv4 addresses DDS may use; the default keeps all traffic on loopback.
  std::vector<std::string> interfaces{"127.0.0.1"};
  /// Unicast discovery peers ("a.b.c.d" or "a.b.c.d:port"); multicast discovery stays on.
  std::vector<std::string> initial_peers{"127.0.0.1"};
  /// Flow controller limit per robot participant, bytes per second (0 = unlimited).
  std::int64_t bandwidth_bytes_per_s = 0;
  /// Flow controller period; 50-100 ms wastes little of the budget (docs/network.md).
  int flow_period_ms = 100;
  /// Largest datagram: near the MTU so a lost fragment costs one repair, not 44.
  int max_message_size_bytes = 1400;
  /// Reliable writers' heartbeat period: 100 ms keeps lossy links from stalling.
  int heartbeat_period_ms = 100;
  /// Participant lease: a dead robot is noticed after about this long.
  double lease_duration_s = 2.0;
  /// IPv4 multicast group for user data ("" = unicast to each reader). On a shared medium
  /// (the namespace TEAM bridge) one datagram then reaches every reader, so the flow
  /// controller's budget is what goes on the wire, not one copy per reader.
  std::string data_multicast;
  /// Map delta writers keep their KEEP_LAST history for a robot's reader whose path opens
  /// late (TRANSIENT_LOCAL; readers that do not ask, like the monitor's, get nothing old).
  /// With DDS-Security a path opens seconds after discovery (docs/security.md); false: volatile.
  bool map_history = true;

  template <class V>
  void visitFields(V& v) {
    v("interfaces", interfaces);
    v("initial_peers", initial_peers);
    v("bandwidth_bytes_per_s", bandwidth_bytes_per_s);
    v("flow_period_ms", flow_period_ms);
    v("max_message_size_bytes", max_message_size_bytes);
    v("heartbeat_period_ms", heartbeat_period_ms);
    v("lease_duration_s", lease_duration_s);
    v("data_multicast", data_multicast);
    v("map_history", map_history);
  }
  void validate(config::Issues& issues) const;
};

/// DDS-Security of the TEAM domain (docs/security.md): where the PKI made by
/// deploy/security/make-certs lives and whether the TEAM participant uses it. The SIM domain
/// is never secured (it models the on-board bus).
struct SecurityConfig {
  bool enabled = false;          ///< off: the participant QoS is left untouched
  /// make-certs output directory (absolute, or relative to the working directory; make-certs' default).
  std::string certs_dir = "runs/pki";
  /// Identity and permissions to use ("" = the TEAM participant's name: robot_K or monitor).
  std::string member;
  /// Smallest UDP datagram with security on: the authentication handshake needs about 5 KB.
  int min_message_size_bytes = 8192;

  template <class V>
  void visitFields(V& v) {
    v("enabled", enabled);
    v("certs_dir", certs_dir);
    v("member", member);
    v("min_message_size_bytes", min_message_size_bytes);
  }
  void validate(config::Issues& issues) const;
};

/// DDS settings of a run (docs/architecture.md: two domains per process).
struct DdsConfig {
  int sim_domain = 10;           ///< SIM domain id (sensor/actuator bus)
  int team_domain = 11;          ///< TEAM domain id (radio network)
  std::string profiles_file;     ///< optional Fast DDS XML profiles overriding the presets
  std::int64_t sim_shm_segment_bytes = 8 * 1024 * 1024;  ///< shared-memory segment per SIM participant
  int max_participants_per_host = 40;  ///< unicast discovery probes this many participant ids per peer
  SimTransportConfig sim;
  TeamTransportConfig team;
  SecurityConfig security;       ///< TEAM only; SIM stays unsecured

  template <class V>
  void visitFields(V& v) {
    v("sim_domain", sim_domain);
    v("team_domain", team_domain);
    v("profiles_file", profiles_file);
    v("sim_shm_segment_bytes", sim_shm_segment_bytes);
    v("max_participants_per_host", max_participants_per_host);
    v("sim", sim);
    v("team", team);
    v("security", security);
  }
  void validate(config::Issues& issues) const;
};

}  // namespace murmur::dds
