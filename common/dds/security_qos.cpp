#include "common/dds/security_qos.h"

#include <filesystem>
#include <memory>
#include <system_error>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <unistd.h>

namespace murmur::dds {

namespace fdds = eprosima::fastdds::dds;

void SecurityConfig::validate(config::Issues& issues) const {
  issues.check(!enabled || !certs_dir.empty(), "certs_dir",
               "must name the directory made by deploy/security/make-certs when security is enabled");
  issues.check(min_message_size_bytes >= 8192 && min_message_size_bytes <= 65000, "min_message_size_bytes",
               "must be 8192..65000 (the authentication handshake needs about 5 KB datagrams), got " +
                   std::to_string(min_message_size_bytes));
}

std::string robotMember(int robot) { return "robot_" + std::to_string(robot); }

std::string robotPartition(int robot) { return "robot_" + std::to_string(robot); }

SecurityFiles securityFiles(const std::string& certs_dir, const std::string& member_name) {
  std::error_code ec;
  std::filesystem::path root = std::filesystem::absolute(certs_dir, ec);
  if (ec) root = certs_dir;
  root = root.lexically_normal();
  const std::filesystem::path member = root / "members" / member_name;
  SecurityFiles files;
  files.identity_ca = (root / "ca" / "identity_ca.cert.pem").string();
  files.identity_certificate = (member / "cert.pem").string();
  files.private_key = (member / "key.pem").string();
  files.permissions_ca = (root / "ca" / "permissions_ca.cert.pem").string();
  files.governance = (root / "governance.p7s").string();
  files.permissions = (member / "permissions.p7s").string();
  return files;
}

std::vector<std::string> securityFileProblems(const SecurityFiles& files) {
  const std::pair<const char*, const std::string*> all[] = {
      {"identity CA certificate", &files.identity_ca},   {"identity certificate", &files.identity_certificate},
      {"private key", &files.private_key},               {"permissions CA certificate", &files.permissions_ca},
      {"signed governance", &files.governance},          {"signed permissions", &files.permissions},
  };
  std::vector<std::string> problems;
  for (const auto& [what, path] : all) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(*path, ec)) {
      problems.push_back(std::string(what) + " " + *path + " does not exist (run deploy/security/make-certs)");
    } else if (::access(path->c_str(), R_OK) != 0) {
      problems.push_back(std::string(what) + " " + *path + " is not readable by this user");
    }
  }
  return problems;
}

void applySecurity(fdds::DomainParticipantQos& qos, const SecurityConfig& config, const std::string& member_name) {
  if (!config.enabled) return;
  const SecurityFiles files = securityFiles(config.certs_dir, member_name);
  const auto uri = [](const std::string& path) { return "file://" + path; };
  auto& props = qos.properties().properties();
  const auto set = [&props](const std::string& name, const std::string& value) {
    for (auto& p : props) {
      if (p.name() == name) {
        p.value() = value;
        return;
      }
    }
    props.emplace_back(name, value);
  };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(files.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(files.identity_certificate));
  set("dds.sec.auth.builtin.PKI-DH.private_key", uri(files.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(files.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", uri(files.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", uri(files.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");

  // The authentication handshake sends datagrams of about 5 KB (measured, issue #9): with a
  // limit near the MTU every handshake fails without a clear error.
  const auto min_size = static_cast<std::uint32_t>(config.min_message_size_bytes);
  for (auto& transport : qos.transport().user_transports) {
    if (auto* udp = dynamic_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(transport.get())) {
      if (udp->maxMessageSize < min_size) udp->maxMessageSize = min_size;
      if (udp->sendBufferSize != 0 && udp->sendBufferSize < min_size) udp->sendBufferSize = min_size;
      if (udp->receiveBufferSize != 0 && udp->receiveBufferSize < min_size) udp->receiveBufferSize = min_size;
    }
  }
}

}  // namespace murmur::dds
