// DDS-Security on the TEAM domain, on loopback with UDP only (participantQos of the TEAM domain):
// two team members exchange map deltas; a participant without certificates, one with a
// certificate from another CA under a team member's name and one with a valid identity but
// permissions from another CA exchange nothing with the team; a robot cannot create a writer
// in another robot's partition.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "common/dds/participant_qos.h"
#include "common/dds/security_qos.h"
#include "idl/map_deltaPubSubTypes.h"
#include "tests/security/pki_fixture.h"
#include "tests/support/test_domain.h"

namespace murmur::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr auto kJoinTimeout = std::chrono::seconds(20);
/// How long a participant that should receive nothing is watched after the team has exchanged.
constexpr auto kSilenceWindow = std::chrono::seconds(3);

/// Counts the remote participants this one authorised and refused.
class AuthCounter : public fdds::DomainParticipantListener {
 public:
  void onParticipantAuthentication(fdds::DomainParticipant* /*participant*/,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT)
      ++authorized;
    else
      ++unauthorized;
  }
  std::atomic<int> authorized{0};
  std::atomic<int> unauthorized{0};
};

/// One participant on the TEAM domain with a map-delta topic.
class Member {
 public:
  /// `security` disabled: an unsecured participant.
  Member(const DdsConfig& dds, const SecurityConfig& security, const std::string& member) {
    fdds::DomainParticipantQos qos = participantQos(Domain::kTeam, dds, "sec_test_" + member);
    applySecurity(qos, security, member);
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(dds.team_domain), qos, &auth_,
                                               fdds::StatusMask::none());
    if (participant_ == nullptr) return;
    type_.register_type(participant_);
    topic_ = participant_->create_topic("murmur/team/map_delta", type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~Member() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Member(const Member&) = delete;
  Member& operator=(const Member&) = delete;

  bool ok() const { return participant_ != nullptr && topic_ != nullptr && publisher_ && subscriber_; }

  /// A writer in `partition` (nullptr when access control refuses it).
  fdds::DataWriter* makeWriter(const std::string& partition) {
    fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    qos.data_sharing().off();
    fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
    if (!partition.empty()) pub_qos.partition().push_back(partition.c_str());
    fdds::Publisher* publisher = participant_->create_publisher(pub_qos);
    if (publisher == nullptr) return nullptr;
    return publisher->create_datawriter(topic_, qos);
  }

  /// A reader on every robot's partition.
  fdds::DataReader* makeReader() {
    fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    sub_qos.partition().push_back(kTeamReaderPartition);
    fdds::Subscriber* subscriber = participant_->create_subscriber(sub_qos);
    if (subscriber == nullptr) return nullptr;
    fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    qos.data_sharing().off();
    return subscriber->create_datareader(topic_, qos);
  }

  AuthCounter& auth() { return auth_; }

 private:
  AuthCounter auth_;
  fdds::TypeSupport type_{new msg::MapDeltaPubSubType()};
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Topic* topic_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

msg::MapDelta delta(std::uint16_t robot, std::uint32_t seq) {
  msg::MapDelta m;
  m.robot(robot);
  m.seq(seq);
  m.stamp_ns(1000U * seq);
  return m;
}

/// Takes every sample waiting in `reader`; returns how many came from each robot id (index).
std::vector<int> takeAll(fdds::DataReader* reader, std::vector<int> counts) {
  msg::MapDelta m;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&m, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if (m.robot() >= counts.size()) counts.resize(m.robot() + 1U, 0);
    ++counts[m.robot()];
  }
  return counts;
}

class SecureTeam : public ::testing::Test {
 protected:
  void SetUp() override {
    // Every participant lives in this process: without this Fast DDS hands samples over in
    // memory and the transport (and its security) is bypassed.
    eprosima::fastrtps::LibrarySettingsAttributes settings;
    settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
    ASSERT_FALSE(tmp_.path().empty());
    const std::string domain = " --domain " + std::to_string(domains_.team());
    ASSERT_TRUE(testing::runMakeCerts("--robots 2" + domain + " --out '" + team_dir().string() + "'", tmp_.path() / "log"))
        << "make-certs failed";
    // Another PKI with the same member names: a stranger who copied the team's naming.
    ASSERT_TRUE(testing::runMakeCerts("--robots 2" + domain + " --out '" + rogue_dir().string() + "'", tmp_.path() / "log"));
    // A valid team identity with permissions from the other CA.
    const fs::path mixed = mixed_dir();
    fs::create_directories(mixed / "ca");
    fs::create_directories(mixed / "members" / "robot_2");
    const auto copy = [](const fs::path& from, const fs::path& to) { fs::copy_file(from, to, fs::copy_options::overwrite_existing); };
    copy(team_dir() / "ca" / "identity_ca.cert.pem", mixed / "ca" / "identity_ca.cert.pem");
    copy(team_dir() / "members" / "robot_2" / "cert.pem", mixed / "members" / "robot_2" / "cert.pem");
    copy(team_dir() / "members" / "robot_2" / "key.pem", mixed / "members" / "robot_2" / "key.pem");
    copy(rogue_dir() / "ca" / "permissions_ca.cert.pem", mixed / "ca" / "permissions_ca.cert.pem");
    copy(rogue_dir() / "governance.p7s", mixed / "governance.p7s");
    copy(rogue_dir() / "members" / "robot_2" / "permissions.p7s", mixed / "members" / "robot_2" / "permissions.p7s");

    dds_.sim_domain = domains_.sim();
    dds_.team_domain = domains_.team();
  }

  fs::path team_dir() const { return tmp_.path() / "team"; }
  fs::path rogue_dir() const { return tmp_.path() / "rogue"; }
  fs::path mixed_dir() const { return tmp_.path() / "mixed"; }
  SecurityConfig secured(const fs::path& dir) const {
    SecurityConfig config;
    config.enabled = true;
    config.certs_dir = dir.string();
    return config;
  }

  testing::TempDir tmp_;
  testing::TestDomains domains_;
  DdsConfig dds_;
};

TEST_F(SecureTeam, MembersExchangeAndStrangersGetNothing) {
  Member robot1(dds_, secured(team_dir()), robotMember(1));
  Member robot2(dds_, secured(team_dir()), robotMember(2));
  ASSERT_TRUE(robot1.ok()) << "secured participant robot_1 could not be created";
  ASSERT_TRUE(robot2.ok()) << "secured participant robot_2 could not be created";
  Member unsecured(dds_, SecurityConfig{}, "stranger");
  Member other_ca(dds_, secured(rogue_dir()), robotMember(1));
  Member other_permissions(dds_, secured(mixed_dir()), robotMember(2));
  ASSERT_TRUE(unsecured.ok());
  ASSERT_TRUE(other_ca.ok()) << "a self-consistent PKI creates its participant";
  ASSERT_TRUE(other_permissions.ok()) << "local permissions from the other CA are self-consistent";

  fdds::DataWriter* writer1 = robot1.makeWriter(robotPartition(1));
  fdds::DataReader* reader2 = robot2.makeReader();
  fdds::DataReader* reader_unsecured = unsecured.makeReader();
  fdds::DataReader* reader_other_ca = other_ca.makeReader();
  fdds::DataReader* reader_other_permissions = other_permissions.makeReader();
  fdds::DataWriter* writer_unsecured = unsecured.makeWriter(robotPartition(1));
  fdds::DataWriter* writer_other_ca = other_ca.makeWriter(robotPartition(1));
  fdds::DataWriter* writer_other_permissions = other_permissions.makeWriter(robotPartition(2));
  ASSERT_TRUE(writer1 && reader2 && reader_unsecured && reader_other_ca && reader_other_permissions);
  ASSERT_TRUE(writer_unsecured && writer_other_ca && writer_other_permissions);

  // The team members authenticate each other and match.
  const auto join_deadline = Clock::now() + kJoinTimeout;
  fdds::PublicationMatchedStatus matched;
  while (Clock::now() < join_deadline) {
    writer1->get_publication_matched_status(matched);
    if (matched.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GT(matched.current_count, 0) << "robot_1 and robot_2 never matched with security on";

  // Strangers write robot ids 7, 8, 9; the team writes robot 1. One round: every writer
  // writes once, then a pause.
  std::uint32_t seq = 0;
  const auto write_round = [&] {
    ++seq;
    auto m1 = delta(1, seq);
    auto m7 = delta(7, seq);
    auto m8 = delta(8, seq);
    auto m9 = delta(9, seq);
    writer1->write(&m1);
    writer_unsecured->write(&m7);
    writer_other_ca->write(&m8);
    writer_other_permissions->write(&m9);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  };
  std::vector<int> team_counts;
  const auto exchange_deadline = Clock::now() + kJoinTimeout;
  while (Clock::now() < exchange_deadline && (team_counts.size() < 2 || team_counts[1] == 0)) {
    write_round();
    team_counts = takeAll(reader2, team_counts);
  }
  ASSERT_GE(team_counts.size(), 2U);
  EXPECT_GT(team_counts[1], 0) << "robot_2 received nothing from robot_1";

  // Keep every writer talking for a while and watch the strangers.
  const auto silence_end = Clock::now() + kSilenceWindow;
  std::vector<int> unsecured_counts;
  std::vector<int> other_ca_counts;
  std::vector<int> other_permissions_counts;
  while (Clock::now() < silence_end) {
    write_round();
    team_counts = takeAll(reader2, team_counts);
    unsecured_counts = takeAll(reader_unsecured, unsecured_counts);
    other_ca_counts = takeAll(reader_other_ca, other_ca_counts);
    other_permissions_counts = takeAll(reader_other_permissions, other_permissions_counts);
  }
  const auto received_from_team = [](const std::vector<int>& counts) { return counts.size() > 1 ? counts[1] : 0; };
  EXPECT_EQ(received_from_team(unsecured_counts), 0) << "an unauthenticated participant read team data";
  EXPECT_EQ(received_from_team(other_ca_counts), 0) << "a certificate from another CA read team data";
  EXPECT_EQ(received_from_team(other_permissions_counts), 0) << "permissions from another CA read team data";
  team_counts.resize(10, 0);
  EXPECT_EQ(team_counts[7], 0) << "the team accepted data from an unauthenticated participant";
  EXPECT_EQ(team_counts[8], 0) << "the team accepted data from another CA's certificate";
  EXPECT_EQ(team_counts[9], 0) << "the team accepted data under permissions from another CA";

  // Rejections are visible to the application (and so can be counted and logged once).
  EXPECT_GE(robot1.auth().authorized.load(), 1);
  EXPECT_GE(robot2.auth().unauthorized.load() + robot1.auth().unauthorized.load(), 1)
      << "no failed authentication was reported to the team";
}

TEST_F(SecureTeam, ARobotCannotPublishInAnotherRobotsPartition) {
  Member robot2(dds_, secured(team_dir()), robotMember(2));
  ASSERT_TRUE(robot2.ok());
  EXPECT_NE(robot2.makeWriter(robotPartition(2)), nullptr) << "robot_2 may publish its own deltas";
  EXPECT_EQ(robot2.makeWriter(robotPartition(1)), nullptr) << "robot_2 created a writer in robot_1's partition";
  EXPECT_EQ(robot2.makeWriter(""), nullptr) << "robot_2 created a writer in the default partition";
  Member monitor(dds_, secured(team_dir()), kMonitorMember);
  ASSERT_TRUE(monitor.ok());
  EXPECT_NE(monitor.makeReader(), nullptr) << "the monitor may subscribe";
  EXPECT_EQ(monitor.makeWriter(robotPartition(1)), nullptr) << "the monitor may only subscribe";
}

TEST_F(SecureTeam, MissingCertificatesFailParticipantCreation) {
  Member nobody(dds_, secured(tmp_.path() / "empty"), robotMember(1));
  EXPECT_FALSE(nobody.ok());
  const auto problems = securityFileProblems(securityFiles((tmp_.path() / "empty").string(), robotMember(1)));
  EXPECT_EQ(problems.size(), 6U) << "every missing file is named before Fast DDS's generic error";
}

}  // namespace
}  // namespace murmur::dds
