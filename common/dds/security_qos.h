#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "common/config/config_issues.h"
#include "common/dds/dds_config.h"

namespace murmur::dds {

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

namespace murmur::dds {

/// Why a member's own credentials cannot authenticate, found before Fast DDS tries (whose
/// own error is a generic "cannot create participant" or a handshake retried forever).
enum class CredentialProblem {
  kMissingFile,         ///< a file does not exist or is unreadable
  kBadFile,             ///< a file is not PEM / S/MIME / the expected XML
  kExpired,             ///< the identity certificate (or its CA) is past its notAfter
  kNotYetValid,         ///< the identity certificate (or its CA) is before its notBefore
  kWrongCa,             ///< the identity certificate is not signed by the identity CA
  kKeyMismatch,         ///< the private key does not belong to the identity certificate
  kPermissionsWrongCa,  ///< governance or permissions not signed by the permissions CA
  kSubjectMismatch,     ///< the permissions grant names another subject than the certificate
  kMissingPermissions,  ///< the permissions grant nothing on the TEAM domain
  kPermissionsExpired,  ///< the permissions grant is outside its validity
};

/// YAML/log spellings of CredentialProblem.
constexpr std::array<std::pair<CredentialProblem, const char*>, 10> enumNames(CredentialProblem) {
  return {{{CredentialProblem::kMissingFile, "missing file"},
           {CredentialProblem::kBadFile, "unreadable file"},
           {CredentialProblem::kExpired, "expired"},
           {CredentialProblem::kNotYetValid, "not yet valid"},
           {CredentialProblem::kWrongCa, "wrong CA"},
           {CredentialProblem::kKeyMismatch, "key mismatch"},
           {CredentialProblem::kPermissionsWrongCa, "permissions from another CA"},
           {CredentialProblem::kSubjectMismatch, "subject mismatch"},
           {CredentialProblem::kMissingPermissions, "missing permissions"},
           {CredentialProblem::kPermissionsExpired, "permissions expired"}}};
}

/// The words of a problem kind ("expired", "wrong CA", ...).
const char* problemName(CredentialProblem problem);

/// One problem of a member's credentials, with the file and the reason in words.
struct CredentialFinding {
  CredentialProblem problem;
  std::string reason;  ///< e.g. "expired: identity certificate .../cert.pem is valid until 2026-01-01 00:00:00 UTC"
};

/// Checks `member_name`'s files like `openssl verify` and `openssl smime -verify` would, at
/// `now_unix_s`, for TEAM domain `domain_id`: certificate chain and validity, key pair,
/// signatures of governance and permissions, grant subject, domain and validity. Empty when
/// the credentials should authenticate. Reads the files; never throws.
std::vector<CredentialFinding> checkCredentials(const SecurityFiles& files, const std::string& member_name, int domain_id,
                                                std::int64_t now_unix_s);

}  // namespace murmur::dds
