// The DDS-Security property builder and the certificate script (deploy/security/make-certs):
// properties and transport limits, config validation, key modes, idempotence, signatures.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>
#include <map>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include "common/dds/security_qos.h"
#include "tests/security/pki_fixture.h"

namespace murmur::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace fs = std::filesystem;

std::map<std::string, std::string> propertiesOf(const fdds::DomainParticipantQos& qos) {
  std::map<std::string, std::string> out;
  for (const auto& p : qos.properties().properties())
    if (p.name().rfind("dds.sec.", 0) == 0) out[p.name()] = p.value();  // the default QoS has others
  return out;
}

std::string readFile(const fs::path& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) return {};
  std::string text(static_cast<std::size_t>(size), '\0');
  std::ifstream in(path, std::ios::binary);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  return text;
}

unsigned modeOf(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return 0;
  return st.st_mode & 0777U;
}

TEST(SecurityQos, DisabledLeavesTheQosUntouched) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  const fdds::DomainParticipantQos before = qos;
  SecurityConfig config;
  config.certs_dir = "/somewhere";
  applySecurity(qos, config, robotMember(1));
  EXPECT_EQ(qos, before);
}

TEST(SecurityQos, SetsTheBuiltinPluginsWithFileUris) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  SecurityConfig config;
  config.enabled = true;
  config.certs_dir = "/pki/team/";
  applySecurity(qos, config, robotMember(3));
  const auto props = propertiesOf(qos);
  const std::map<std::string, std::string> expected = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", "file:///pki/team/ca/identity_ca.cert.pem"},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", "file:///pki/team/members/robot_3/cert.pem"},
      {"dds.sec.auth.builtin.PKI-DH.private_key", "file:///pki/team/members/robot_3/key.pem"},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", "file:///pki/team/ca/permissions_ca.cert.pem"},
      {"dds.sec.access.builtin.Access-Permissions.governance", "file:///pki/team/governance.p7s"},
      {"dds.sec.access.builtin.Access-Permissions.permissions", "file:///pki/team/members/robot_3/permissions.p7s"},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  EXPECT_EQ(props, expected);

  // Applying twice (or over a profile that already names a file) replaces, never duplicates.
  const std::size_t count = qos.properties().properties().size();
  applySecurity(qos, config, kMonitorMember);
  EXPECT_EQ(qos.properties().properties().size(), count);
  EXPECT_EQ(propertiesOf(qos)["dds.sec.auth.builtin.PKI-DH.private_key"], "file:///pki/team/members/monitor/key.pem");
}

TEST(SecurityQos, RelativeCertsDirBecomesAbsolute) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  SecurityConfig config;
  config.enabled = true;
  config.certs_dir = "runs/pki";
  applySecurity(qos, config, robotMember(1));
  const std::string expected = "file://" + (fs::current_path() / "runs/pki/governance.p7s").string();
  EXPECT_EQ(propertiesOf(qos)["dds.sec.access.builtin.Access-Permissions.governance"], expected);
}

TEST(SecurityQos, RaisesSmallUdpDatagramLimits) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  auto small = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  small->maxMessageSize = 1400;
  auto large = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  large->maxMessageSize = 60000;
  qos.transport().user_transports = {small, large};
  SecurityConfig config;
  config.enabled = true;
  config.certs_dir = "/pki";
  applySecurity(qos, config, robotMember(1));
  EXPECT_EQ(small->maxMessageSize, static_cast<std::uint32_t>(config.min_message_size_bytes));
  EXPECT_EQ(large->maxMessageSize, 60000U);
}

TEST(SecurityQos, ValidateNamesBadFields) {
  SecurityConfig config;
  config::Issues ok;
  config.validate(ok);
  EXPECT_TRUE(ok.empty());

  config.enabled = true;
  config.certs_dir = "";
  config.min_message_size_bytes = 1400;
  config::Issues bad;
  config.validate(bad);
  ASSERT_EQ(bad.all().size(), 2U);
  EXPECT_EQ(bad.all()[0].key, "certs_dir");
  EXPECT_EQ(bad.all()[1].key, "min_message_size_bytes");
  config = SecurityConfig{};
  config.member = "../robot_1";
  config::Issues member;
  config.validate(member);
  ASSERT_EQ(member.all().size(), 1U);
  EXPECT_EQ(member.all()[0].key, "member");
}

TEST(SecurityQos, MemberAndPartitionNamesMatchTheGrants) {
  EXPECT_EQ(robotMember(7), "robot_7");
  EXPECT_EQ(robotPartition(7), "robot_7");
  EXPECT_STREQ(kMonitorMember, "monitor");
  EXPECT_STREQ(kTeamReaderPartition, "robot_*");
}

TEST(MakeCerts, WritesEveryMemberWithPrivateKeysOnlyForTheOwner) {
  testing::TempDir tmp;
  ASSERT_FALSE(tmp.path().empty());
  const fs::path pki = tmp.path() / "pki";
  ASSERT_TRUE(testing::runMakeCerts("--robots 2 --domain 42 --out '" + pki.string() + "'", tmp.path() / "log"))
      << readFile(tmp.path() / "log");
  for (const std::string member : {"robot_1", "robot_2", "monitor"}) {
    const auto files = securityFiles(pki.string(), member);
    EXPECT_TRUE(securityFileProblems(files).empty()) << member;
    EXPECT_EQ(modeOf(files.private_key), 0600U) << member;
    const std::string permissions = readFile(pki / "members" / member / "permissions.xml");
    // RFC 2253 order, as Fast DDS 2.9 compares it.
    EXPECT_NE(permissions.find("<subject_name>CN=" + member + ",O=murmur,C=US</subject_name>"), std::string::npos);
    EXPECT_NE(permissions.find("<id>42</id>"), std::string::npos);
  }
  EXPECT_EQ(modeOf(pki / "ca" / "identity_ca.key.pem"), 0600U);
  EXPECT_EQ(modeOf(pki / "ca" / "permissions_ca.key.pem"), 0600U);
  EXPECT_FALSE(fs::exists(pki / "members" / "robot_3"));
  // The monitor may only subscribe.
  EXPECT_EQ(readFile(pki / "members" / "monitor" / "permissions.xml").find("<publish>"), std::string::npos);
  const std::string robot1 = readFile(pki / "members" / "robot_1" / "permissions.xml");
  EXPECT_NE(robot1.find("<partition>robot_1</partition>"), std::string::npos);
  EXPECT_EQ(robot1.find("<partition>robot_2</partition>"), std::string::npos);

  const std::string verify = "openssl smime -verify -in '" + (pki / "governance.p7s").string() + "' -CAfile '" +
                             (pki / "ca" / "permissions_ca.cert.pem").string() + "' > /dev/null 2>&1";
  EXPECT_EQ(std::system(verify.c_str()), 0) << "governance is not signed by the permissions CA";
}

TEST(MakeCerts, RerunAddsMembersAndKeepsExistingKeys) {
  testing::TempDir tmp;
  ASSERT_FALSE(tmp.path().empty());
  const fs::path pki = tmp.path() / "pki";
  const std::string out = " --out '" + pki.string() + "'";
  ASSERT_TRUE(testing::runMakeCerts("--robots 1" + out, tmp.path() / "log"));
  const std::string key1 = readFile(pki / "members" / "robot_1" / "key.pem");
  const std::string cert1 = readFile(pki / "members" / "robot_1" / "cert.pem");
  const std::string ca = readFile(pki / "ca" / "identity_ca.key.pem");
  const std::string signed1 = readFile(pki / "members" / "robot_1" / "permissions.p7s");
  ASSERT_FALSE(key1.empty());

  // Read the team size from a scenario this time.
  const fs::path scenario = tmp.path() / "scenario.yaml";
  std::ofstream(scenario) << "name: t\nteam:\n  robots: 3\ndds:\n  team_domain: 11\n";
  ASSERT_TRUE(testing::runMakeCerts("--scenario '" + scenario.string() + "'" + out, tmp.path() / "log"))
      << readFile(tmp.path() / "log");
  EXPECT_EQ(readFile(pki / "members" / "robot_1" / "key.pem"), key1);
  EXPECT_EQ(readFile(pki / "members" / "robot_1" / "cert.pem"), cert1);
  EXPECT_EQ(readFile(pki / "ca" / "identity_ca.key.pem"), ca);
  EXPECT_EQ(readFile(pki / "members" / "robot_1" / "permissions.p7s"), signed1) << "unchanged grants are not re-signed";
  EXPECT_TRUE(securityFileProblems(securityFiles(pki.string(), "robot_3")).empty());
}

TEST(MakeCerts, RefusesBadInputWithAReason) {
  testing::TempDir tmp;
  ASSERT_FALSE(tmp.path().empty());
  const fs::path log = tmp.path() / "log";
  EXPECT_FALSE(testing::runMakeCerts("--out '" + tmp.path().string() + "/a'", log));
  EXPECT_NE(readFile(log).find("team size unknown"), std::string::npos);
  EXPECT_FALSE(testing::runMakeCerts("--robots zero --out '" + tmp.path().string() + "/a'", log));
  EXPECT_NE(readFile(log).find("team.robots must be"), std::string::npos);
  EXPECT_FALSE(testing::runMakeCerts("--scenario /nonexistent.yaml", log));
  EXPECT_NE(readFile(log).find("cannot read scenario"), std::string::npos);
}

TEST(SecurityFiles, MissingFilesAreNamed) {
  const auto problems = securityFileProblems(securityFiles("/nonexistent-pki", robotMember(1)));
  ASSERT_EQ(problems.size(), 6U);
  EXPECT_NE(problems[0].find("/nonexistent-pki/ca/identity_ca.cert.pem does not exist"), std::string::npos);
}

}  // namespace
}  // namespace murmur::dds
