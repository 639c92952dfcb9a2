#pragma once

#include <string>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "common/config/config_issues.h"

namespace murmur::dds {

/// DDS-Security of the TEAM domain (docs/security.md): where the PKI made by
/// deploy/security/make-certs lives and whether participants use it.
struct SecurityConfig {
  bool enabled = false;          ///< off: the participant QoS is left untouched
  std::string certs_dir;         ///< make-certs output directory (absolute, or relative to the working directory)
  /// Smallest UDP datagram with security on: the authentication handshake needs about 5 KB.
  int min_message_size_bytes = 8192;

  template <class V>
  void visitFields(V& v) {
    v("enabled", enabled);
    v("certs_dir", certs_dir);
    v("min_message_size_bytes", min_message_size_bytes);
  }
  void validate(config::Issues& issues) const;
};

/// The member name of a robot's identity and permissions ("robot_3") for robot ids 1..N.
std::string robotMember(int robot);
/// The member name of the monitor's identity and permissions.
inline constexpr const char* kMonitorMember = "monitor";
/// Partition a robot's TEAM writers must use: the permissions grant robot K publication only there.
std::string robotPartition(int robot);
/// Partition expression of TEAM readers: matches every robot's partition (and is what the grants allow).
inline constexpr const char* kTeamReaderPartition = "robot_*";

/// Paths of one member's security files inside a make-certs directory.
struct SecurityFiles {
  std::string identity_ca;           ///< ca/identity_ca.cert.pem
  std::string identity_certificate;  ///< members/<name>/cert.pem
  std::string private_key;           ///< members/<name>/key.pem
  std::string permissions_ca;        ///< ca/permissions_ca.cert.pem
  std::string governance;            ///< governance.p7s
  std::string permissions;           ///< members/<name>/permissions.p7s
};

/// The files `member_name` uses under `certs_dir` (absolute paths; nothing is read).
SecurityFiles securityFiles(const std::string& certs_dir, const std::string& member_name);

/// Why a member's security files cannot be used; empty when all exist and are readable.
/// Reads only file metadata (no parsing), so a bad certificate still fails later in Fast DDS.
std::vector<std::string> securityFileProblems(const SecurityFiles& files);

/// Turns on DDS-Security in `qos` for `member_name` (builtin PKI-DH authentication,
/// Access-Permissions and AES-GCM-GMAC crypto, files as file:// URIs) and raises every UDPv4
/// transport's max message size to `config.min_message_size_bytes`. Does nothing unless
/// `config.enabled`. Pure: checks no files (see securityFileProblems).
void applySecurity(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityConfig& config,
                   const std::string& member_name);

}  // namespace murmur::dds
