// checkCredentials (common/dds/security_qos.h): each reason a member's own credentials cannot
// authenticate is found before Fast DDS tries and named in words; a secured DdsNode refuses to
// start with that reason.
#include <gtest/gtest.h>

#include <ctime>
#include <fstream>
#include <regex>
#include <sstream>

#include "common/dds/dds_node.h"
#include "common/dds/security_qos.h"
#include "tests/security/pki_fixture.h"
#include "tests/support/test_domain.h"

namespace murmur::dds {
namespace {

namespace fs = std::filesystem;

constexpr int kDomain = 11;

std::int64_t now() { return static_cast<std::int64_t>(std::time(nullptr)); }

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class Credentials : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new testing::TempDir();
    ASSERT_TRUE(testing::runMakeCerts("--robots 2 --domain " + std::to_string(kDomain) + " --out '" + (root() / "team").string() + "'",
                                      root() / "log"))
        << readFile(root() / "log");
    ASSERT_TRUE(testing::runMakeCerts("--robots 2 --domain " + std::to_string(kDomain) + " --out '" + (root() / "rogue").string() + "'",
                                      root() / "log"));
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }
  static fs::path root() { return tmp_->path(); }

  /// A copy of the team's PKI to damage, under a fresh name.
  fs::path copyOfTeam(const std::string& name) const {
    const fs::path dir = root() / name;
    fs::remove_all(dir);
    fs::copy(root() / "team", dir, fs::copy_options::recursive);
    return dir;
  }
  static void replace(const fs::path& from, const fs::path& to) { fs::copy_file(from, to, fs::copy_options::overwrite_existing); }

  /// The problems of robot_1's credentials in `dir`, checked at `at_s`.
  static std::vector<CredentialFinding> check(const fs::path& dir, std::int64_t at_s = now(), int domain = kDomain,
                                              const std::string& member = "robot_1") {
    return checkCredentials(securityFiles(dir.string(), member), member, domain, at_s);
  }
  static bool has(const std::vector<CredentialFinding>& findings, CredentialProblem problem) {
    for (const CredentialFinding& f : findings)
      if (f.problem == problem) return true;
    return false;
  }
  static std::string describe(const std::vector<CredentialFinding>& findings) {
    std::string text;
    for (const CredentialFinding& f : findings) text += f.reason + "\n";
    return text;
  }

  static testing::TempDir* tmp_;
};

testing::TempDir* Credentials::tmp_ = nullptr;

TEST_F(Credentials, TheTeamsOwnCredentialsPass) {
  for (const std::string member : {"robot_1", "robot_2", "monitor"})
    EXPECT_TRUE(check(root() / "team", now(), kDomain, member).empty()) << member << ": " << describe(check(root() / "team", now(), kDomain, member));
}

TEST_F(Credentials, ExpiredAndNotYetValid) {
  const std::int64_t in_20_years = now() + 20LL * 365 * 86400;
  const auto late = check(root() / "team", in_20_years);
  ASSERT_TRUE(has(late, CredentialProblem::kExpired)) << describe(late);
  EXPECT_NE(describe(late).find("expired: "), std::string::npos);
  EXPECT_NE(describe(late).find("was valid until"), std::string::npos);
  const auto early = check(root() / "team", 946684800);  // 2000-01-01
  EXPECT_TRUE(has(early, CredentialProblem::kNotYetValid)) << describe(early);
}

TEST_F(Credentials, CertificateFromAnotherCa) {
  const fs::path dir = copyOfTeam("wrong_ca");
  replace(root() / "rogue" / "members" / "robot_1" / "cert.pem", dir / "members" / "robot_1" / "cert.pem");
  replace(root() / "rogue" / "members" / "robot_1" / "key.pem", dir / "members" / "robot_1" / "key.pem");
  const auto findings = check(dir);
  ASSERT_EQ(findings.size(), 1U) << describe(findings);
  EXPECT_EQ(findings[0].problem, CredentialProblem::kWrongCa);
  EXPECT_NE(findings[0].reason.find("wrong CA: identity certificate"), std::string::npos) << findings[0].reason;
}

TEST_F(Credentials, KeyOfAnotherMember) {
  const fs::path dir = copyOfTeam("wrong_key");
  replace(dir / "members" / "robot_2" / "key.pem", dir / "members" / "robot_1" / "key.pem");
  const auto findings = check(dir);
  ASSERT_EQ(findings.size(), 1U) << describe(findings);
  EXPECT_EQ(findings[0].problem, CredentialProblem::kKeyMismatch);
}

TEST_F(Credentials, PermissionsAndGovernanceFromAnotherCa) {
  const fs::path dir = copyOfTeam("wrong_permissions_ca");
  replace(root() / "rogue" / "members" / "robot_1" / "permissions.p7s", dir / "members" / "robot_1" / "permissions.p7s");
  replace(root() / "rogue" / "governance.p7s", dir / "governance.p7s");
  const auto findings = check(dir);
  ASSERT_EQ(findings.size(), 2U) << describe(findings);
  EXPECT_EQ(findings[0].problem, CredentialProblem::kPermissionsWrongCa);
  EXPECT_EQ(findings[1].problem, CredentialProblem::kPermissionsWrongCa);
  EXPECT_NE(findings[1].reason.find("permissions from another CA: permissions"), std::string::npos) << findings[1].reason;
}

TEST_F(Credentials, SubjectMismatch) {
  // robot_2's grant (correctly signed) in robot_1's folder.
  const fs::path dir = copyOfTeam("subject");
  replace(dir / "members" / "robot_2" / "permissions.p7s", dir / "members" / "robot_1" / "permissions.p7s");
  const auto findings = check(dir);
  ASSERT_EQ(findings.size(), 1U) << describe(findings);
  EXPECT_EQ(findings[0].problem, CredentialProblem::kSubjectMismatch);
  EXPECT_NE(findings[0].reason.find("grants CN=robot_2,O=murmur,C=US"), std::string::npos) << findings[0].reason;
  // robot_1's whole folder used as robot_2: the certificate names another member.
  const fs::path swapped = copyOfTeam("swapped");
  fs::remove_all(swapped / "members" / "robot_2");
  fs::copy(swapped / "members" / "robot_1", swapped / "members" / "robot_2", fs::copy_options::recursive);
  const auto as_robot2 = check(swapped, now(), kDomain, "robot_2");
  EXPECT_TRUE(has(as_robot2, CredentialProblem::kSubjectMismatch)) << describe(as_robot2);
}

TEST_F(Credentials, MissingPermissionsForTheDomain) {
  const auto findings = check(root() / "team", now(), kDomain + 7);
  ASSERT_EQ(findings.size(), 2U) << describe(findings);
  EXPECT_EQ(findings[0].problem, CredentialProblem::kMissingPermissions);  // governance
  EXPECT_EQ(findings[1].problem, CredentialProblem::kMissingPermissions);  // grant
  EXPECT_NE(findings[1].reason.find("allows nothing on TEAM domain 18"), std::string::npos) << findings[1].reason;
}

TEST_F(Credentials, ExpiredGrant) {
  // A grant that ended in 2020, signed by the team's own permissions CA.
  const fs::path dir = copyOfTeam("old_grant");
  const fs::path xml = dir / "members" / "robot_1" / "permissions.xml";
  const std::string text = std::regex_replace(readFile(xml), std::regex("<not_after>[^<]*</not_after>"), "<not_after>2020-01-01T00:00:00</not_after>");
  std::ofstream(xml) << text;
  const std::string sign = "openssl smime -sign -text -in '" + xml.string() + "' -out '" + (dir / "members" / "robot_1" / "permissions.p7s").string() +
                           "' -signer '" + (dir / "ca" / "permissions_ca.cert.pem").string() + "' -inkey '" +
                           (dir / "ca" / "permissions_ca.key.pem").string() + "'";
  ASSERT_EQ(std::system(sign.c_str()), 0);
  const auto findings = check(dir);
  ASSERT_EQ(findings.size(), 1U) << describe(findings);
  EXPECT_EQ(findings[0].problem, CredentialProblem::kPermissionsExpired);
  EXPECT_NE(findings[0].reason.find("to 2020-01-01T00:00:00"), std::string::npos) << findings[0].reason;
}

TEST_F(Credentials, MissingAndUnreadableFiles) {
  const fs::path dir = copyOfTeam("missing");
  fs::remove(dir / "members" / "robot_1" / "permissions.p7s");
  const auto missing = check(dir);
  ASSERT_EQ(missing.size(), 1U) << describe(missing);
  EXPECT_EQ(missing[0].problem, CredentialProblem::kMissingFile);
  std::ofstream(dir / "members" / "robot_1" / "permissions.p7s") << "not a signature";
  std::ofstream(dir / "members" / "robot_1" / "cert.pem") << "not a certificate";
  const auto junk = check(dir);
  ASSERT_EQ(junk.size(), 1U) << describe(junk);
  EXPECT_EQ(junk[0].problem, CredentialProblem::kBadFile);
}

TEST_F(Credentials, ASecuredNodeRefusesToStartWithTheReason) {
  const fs::path dir = copyOfTeam("node");
  replace(dir / "members" / "robot_2" / "key.pem", dir / "members" / "robot_1" / "key.pem");
  DdsConfig config;
  config.team_domain = kDomain;
  config.security.enabled = true;
  config.security.certs_dir = dir.string();
  try {
    DdsNode node(Domain::kTeam, config, "robot_1");
    FAIL() << "a secured node started with another member's key";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("key mismatch: private key"), std::string::npos) << e.what();
  }
  // SIM is never secured: the same config makes a SIM node without looking at the files.
  testing::TestDomains domains;
  config.sim_domain = domains.sim();
  DdsNode sim(Domain::kSim, config, "robot_1_sim");
  EXPECT_FALSE(sim.secured());
}

TEST(CredentialProblemNames, EveryKindHasWords) {
  for (const auto& [value, name] : enumNames(CredentialProblem{})) EXPECT_STREQ(problemName(value), name);
}

}  // namespace
}  // namespace murmur::dds
