#include "common/dds/dds_config.h"

#include <arpa/inet.h>

namespace murmur::dds {
namespace {

bool isIpv4(const std::string& text) {
  in_addr addr{};
  return inet_pton(AF_INET, text.c_str(), &addr) == 1;
}

bool isPeer(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return isIpv4(text);
  const std::string port = text.substr(colon + 1);
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) return false;
  return isIpv4(text.substr(0, colon)) && std::stoi(port) > 0 && std::stoi(port) < 65536;
}

void checkAddresses(config::Issues& issues, const std::vector<std::string>& interfaces, const std::vector<std::string>& peers) {
  for (std::size_t i = 0; i < interfaces.size(); ++i)
    issues.check(isIpv4(interfaces[i]), "interfaces[" + std::to_string(i) + "]", "not an IPv4 address: '" + interfaces[i] + "'");
  for (std::size_t i = 0; i < peers.size(); ++i)
    issues.check(isPeer(peers[i]), "initial_peers[" + std::to_string(i) + "]", "expected a.b.c.d or a.b.c.d:port, got '" + peers[i] + "'");
}

}  // namespace

void SimTransportConfig::validate(config::Issues& issues) const {
  checkAddresses(issues, interfaces, initial_peers);
  issues.check(!interfaces.empty(), "interfaces", "must list at least one address (discovery needs one)");
}

void TeamTransportConfig::validate(config::Issues& issues) const {
  checkAddresses(issues, interfaces, initial_peers);
  issues.check(bandwidth_bytes_per_s >= 0, "bandwidth_bytes_per_s", "must be >= 0 (0 = unlimited)");
  issues.check(bandwidth_bytes_per_s == 0 || bandwidth_bytes_per_s * flow_period_ms / 1000 >= max_message_size_bytes,
               "bandwidth_bytes_per_s", "must allow at least one datagram (max_message_size_bytes) per flow period");
  issues.check(flow_period_ms >= 10 && flow_period_ms <= 10000, "flow_period_ms", "must be in 10..10000");
  issues.check(max_message_size_bytes >= 512 && max_message_size_bytes <= 65000, "max_message_size_bytes", "must be in 512..65000");
  issues.check(heartbeat_period_ms >= 10 && heartbeat_period_ms <= 60000, "heartbeat_period_ms", "must be in 10..60000");
  issues.check(lease_duration_s >= 0.5, "lease_duration_s", "must be >= 0.5");
  in_addr group{};
  issues.check(data_multicast.empty() || (inet_pton(AF_INET, data_multicast.c_str(), &group) == 1 && (ntohl(group.s_addr) >> 28) == 0xE),
               "data_multicast", "must be empty or an IPv4 multicast address (224.0.0.0/4)");
}

void SecurityConfig::validate(config::Issues& issues) const {
  issues.check(!enabled || !certs_dir.empty(), "certs_dir",
               "must name the directory made by deploy/security/make-certs when security is enabled");
  issues.check(member.find('/') == std::string::npos && member != "." && member != "..", "member",
               "must be a member name made by make-certs (robot_K or monitor), got '" + member + "'");
  issues.check(min_message_size_bytes >= 8192 && min_message_size_bytes <= 65000, "min_message_size_bytes",
               "must be 8192..65000 (the authentication handshake needs about 5 KB datagrams), got " +
                   std::to_string(min_message_size_bytes));
}

void DdsConfig::validate(config::Issues& issues) const {
  // Fast DDS maps domain ids to UDP ports 7400 + 250 * id: 232 is the largest that fits.
  issues.check(sim_domain >= 0 && sim_domain <= 232, "sim_domain", "must be in 0..232");
  issues.check(team_domain >= 0 && team_domain <= 232, "team_domain", "must be in 0..232");
  issues.check(sim_domain != team_domain, "team_domain", "must differ from sim_domain");
  issues.check(sim_shm_segment_bytes >= 1 << 20, "sim_shm_segment_bytes", "must be at least 1 MiB");
  issues.check(max_participants_per_host >= 1 && max_participants_per_host <= 120, "max_participants_per_host", "must be in 1..120");
}

}  // namespace murmur::dds
