#include "common/dds/security_qos.h"

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <system_error>

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <unistd.h>

namespace murmur::dds {

namespace fdds = eprosima::fastdds::dds;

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

  // The authentication handshake sends datagrams of about 5 KB (measured): with a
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

// Credential checks with OpenSSL's C API (libcrypto comes with Fast DDS's security plugins:
// the fastrtps CMake target links OpenSSL::Crypto publicly).
namespace murmur::dds {
namespace {

struct OsslFree {
  void operator()(BIO* p) const { BIO_free(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
  void operator()(X509_STORE_CTX* p) const { X509_STORE_CTX_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
template <class T>
using Owned = std::unique_ptr<T, OsslFree>;

std::string lastOpensslError() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "no detail";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

std::string bioText(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  return size > 0 ? std::string(data, static_cast<std::size_t>(size)) : std::string();
}

std::string timeText(const ASN1_TIME* time) {
  Owned<BIO> bio(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(bio.get(), time);
  return bioText(bio.get());
}

std::string subjectOf(X509* cert) {
  Owned<BIO> bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  return bioText(bio.get());
}

Owned<X509> readCertificate(const std::string& path) {
  Owned<BIO> bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) return nullptr;
  return Owned<X509>(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
}

/// A trust store holding only `ca`, verifying at `now`.
Owned<X509_STORE> storeOf(X509* ca, std::time_t now) {
  Owned<X509_STORE> store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), now);
  return store;
}

/// The signed content of an S/MIME file verified against `store`, or the reason it is not.
std::optional<std::string> verifySmime(const std::string& path, X509_STORE* store, std::string& error) {
  Owned<BIO> in(BIO_new_file(path.c_str(), "r"));
  BIO* content_raw = nullptr;
  Owned<PKCS7> p7(in ? SMIME_read_PKCS7(in.get(), &content_raw) : nullptr);
  Owned<BIO> content(content_raw);
  if (!p7) {
    error = "not an S/MIME signed document (" + lastOpensslError() + ")";
    return std::nullopt;
  }
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store, content.get(), out.get(), PKCS7_TEXT) != 1) {
    error = lastOpensslError();
    return std::nullopt;
  }
  return bioText(out.get());
}

/// Text between `<tag>` and `</tag>` from `from`; npos-safe.
std::optional<std::string> element(const std::string& xml, const std::string& tag, std::size_t from = 0, std::size_t to = std::string::npos) {
  const std::size_t open = xml.find("<" + tag + ">", from);
  if (open == std::string::npos || open >= to) return std::nullopt;
  const std::size_t begin = open + tag.size() + 2;
  const std::size_t close = xml.find("</" + tag + ">", begin);
  if (close == std::string::npos || close > to) return std::nullopt;
  std::string text = xml.substr(begin, close - begin);
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  const std::size_t last = text.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? std::string() : text.substr(first, last - first + 1);
}

/// "YYYY-MM-DDTHH:MM:SS" (UTC) as Unix seconds.
std::optional<std::int64_t> isoSeconds(const std::string& text) {
  std::tm tm{};
  std::istringstream in(text);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return std::nullopt;
  return static_cast<std::int64_t>(timegm(&tm));
}

/// True if some `<domains>` in [from, to) lists `domain_id` (an <id> or an <id_range>).
bool coversDomain(const std::string& xml, int domain_id, std::size_t from, std::size_t to) {
  for (std::size_t at = xml.find("<domains>", from); at != std::string::npos && at < to; at = xml.find("<domains>", at + 1)) {
    const std::size_t end = std::min(to, xml.find("</domains>", at));
    for (std::size_t id = xml.find("<id>", at); id != std::string::npos && id < end; id = xml.find("<id>", id + 1))
      if (element(xml, "id", id, end) == std::to_string(domain_id)) return true;
    for (std::size_t r = xml.find("<id_range>", at); r != std::string::npos && r < end; r = xml.find("<id_range>", r + 1)) {
      const auto lo = element(xml, "min", r, end);
      const auto hi = element(xml, "max", r, end);
      if (lo && std::atoi(lo->c_str()) <= domain_id && (!hi || std::atoi(hi->c_str()) >= domain_id)) return true;
    }
  }
  return false;
}

void checkGrant(const std::string& xml, const std::string& path, const std::string& subject, int domain_id, std::int64_t now,
                std::vector<CredentialFinding>& out) {
  std::vector<std::string> others;
  for (std::size_t at = xml.find("<grant"); at != std::string::npos; at = xml.find("<grant", at + 1)) {
    const std::size_t end = xml.find("</grant>", at);
    const auto grant_subject = element(xml, "subject_name", at, end);
    if (!grant_subject) continue;
    if (*grant_subject != subject) {
      others.push_back(*grant_subject);
      continue;
    }
    const auto not_before = element(xml, "not_before", at, end);
    const auto not_after = element(xml, "not_after", at, end);
    const auto lo = not_before ? isoSeconds(*not_before) : std::nullopt;
    const auto hi = not_after ? isoSeconds(*not_after) : std::nullopt;
    if (!lo || !hi)
      out.push_back({CredentialProblem::kBadFile, "unreadable file: the grant for " + subject + " in " + path + " has no readable validity"});
    else if (now < *lo || now > *hi)
      out.push_back({CredentialProblem::kPermissionsExpired, "permissions expired: the grant for " + subject + " in " + path +
                                                                  " is valid from " + *not_before + " to " + *not_after + " (UTC)"});
    if (!coversDomain(xml, domain_id, at, end))
      out.push_back({CredentialProblem::kMissingPermissions, "missing permissions: the grant for " + subject + " in " + path +
                                                                  " allows nothing on TEAM domain " + std::to_string(domain_id)});
    return;
  }
  std::string listed;
  for (const std::string& o : others) listed += (listed.empty() ? "" : "; ") + o;
  out.push_back({CredentialProblem::kSubjectMismatch, "subject mismatch: " + path + " grants " + (listed.empty() ? "no subject" : listed) +
                                                           ", the identity certificate is " + subject});
}

}  // namespace

const char* problemName(CredentialProblem problem) {
  for (const auto& [value, name] : enumNames(CredentialProblem{}))
    if (value == problem) return name;
  return "unknown";
}

std::vector<CredentialFinding> checkCredentials(const SecurityFiles& files, const std::string& member_name, int domain_id,
                                                std::int64_t now_unix_s) {
  std::vector<CredentialFinding> out;
  for (const std::string& problem : securityFileProblems(files)) out.push_back({CredentialProblem::kMissingFile, "missing file: " + problem});
  if (!out.empty()) return out;
  ERR_clear_error();
  std::time_t now = static_cast<std::time_t>(now_unix_s);
  const auto bad = [&out](const std::string& what, const std::string& path) {
    out.push_back({CredentialProblem::kBadFile, "unreadable file: " + what + " " + path + " is not a PEM certificate (" + lastOpensslError() + ")"});
  };
  Owned<X509> identity_ca = readCertificate(files.identity_ca);
  Owned<X509> cert = readCertificate(files.identity_certificate);
  Owned<X509> permissions_ca = readCertificate(files.permissions_ca);
  if (!identity_ca) bad("identity CA certificate", files.identity_ca);
  if (!cert) bad("identity certificate", files.identity_certificate);
  if (!permissions_ca) bad("permissions CA certificate", files.permissions_ca);
  if (!out.empty()) return out;

  // Identity: chain to the identity CA and validity, like `openssl verify -CAfile`.
  Owned<X509_STORE> identity_store = storeOf(identity_ca.get(), now);
  Owned<X509_STORE_CTX> ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), identity_store.get(), cert.get(), nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int error = X509_STORE_CTX_get_error(ctx.get());
    const bool of_ca = X509_STORE_CTX_get_error_depth(ctx.get()) > 0;
    X509* culprit = of_ca ? identity_ca.get() : cert.get();
    const std::string what = of_ca ? "identity CA certificate " + files.identity_ca : "identity certificate " + files.identity_certificate;
    if (error == X509_V_ERR_CERT_HAS_EXPIRED)
      out.push_back({CredentialProblem::kExpired, "expired: " + what + " was valid until " + timeText(X509_get0_notAfter(culprit))});
    else if (error == X509_V_ERR_CERT_NOT_YET_VALID)
      out.push_back({CredentialProblem::kNotYetValid, "not yet valid: " + what + " is valid from " + timeText(X509_get0_notBefore(culprit))});
    else
      out.push_back({CredentialProblem::kWrongCa, "wrong CA: identity certificate " + files.identity_certificate + " (" + subjectOf(cert.get()) +
                                                      ") is not signed by the identity CA " + files.identity_ca + " (" +
                                                      subjectOf(identity_ca.get()) + "): " + X509_verify_cert_error_string(error)});
  }
  ERR_clear_error();

  // The member's name is its certificate's CN (make-certs): another CN means another member's files.
  const std::string subject = subjectOf(cert.get());
  if (subject.rfind("CN=" + member_name + ",", 0) != 0 && subject != "CN=" + member_name)
    out.push_back({CredentialProblem::kSubjectMismatch, "subject mismatch: identity certificate " + files.identity_certificate + " is " +
                                                            subject + ", not member " + member_name});

  Owned<BIO> key_bio(BIO_new_file(files.private_key.c_str(), "r"));
  Owned<EVP_PKEY> key(key_bio ? PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!key)
    out.push_back({CredentialProblem::kBadFile, "unreadable file: private key " + files.private_key + " is not an unencrypted PEM key"});
  else if (X509_check_private_key(cert.get(), key.get()) != 1)
    out.push_back({CredentialProblem::kKeyMismatch, "key mismatch: private key " + files.private_key + " does not belong to " +
                                                        files.identity_certificate});
  ERR_clear_error();

  // Governance and permissions: S/MIME signatures by the permissions CA.
  if (X509_cmp_time(X509_get0_notAfter(permissions_ca.get()), &now) < 0)
    out.push_back({CredentialProblem::kExpired, "expired: permissions CA certificate " + files.permissions_ca + " was valid until " +
                                                    timeText(X509_get0_notAfter(permissions_ca.get()))});
  Owned<X509_STORE> permissions_store = storeOf(permissions_ca.get(), now);
  for (const auto& [what, path] : {std::pair<std::string, std::string>{"governance", files.governance}, {"permissions", files.permissions}}) {
    std::string error;
    const std::optional<std::string> xml = verifySmime(path, permissions_store.get(), error);
    if (!xml) {
      out.push_back({CredentialProblem::kPermissionsWrongCa, "permissions from another CA: " + what + " " + path +
                                                                 " does not verify against the permissions CA " + files.permissions_ca + " (" +
                                                                 subjectOf(permissions_ca.get()) + "): " + error});
      continue;
    }
    if (what == "governance") {
      if (!coversDomain(*xml, domain_id, 0, xml->size()))
        out.push_back({CredentialProblem::kMissingPermissions, "missing permissions: governance " + path + " has no rule for TEAM domain " +
                                                                    std::to_string(domain_id)});
    } else {
      checkGrant(*xml, path, subjectOf(cert.get()), domain_id, now_unix_s, out);
    }
  }
  return out;
}

}  // namespace murmur::dds
