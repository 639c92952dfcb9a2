// Fast DDS XML profiles merged over murmur's QoS (common/dds/qos_profiles): what a profile sets
// replaces murmur's policy, what it leaves out stays murmur's; TEAM keeps its radio (no data
// sharing, asynchronous publishing through murmur's flow controller); a misspelt profile name
// is an error. The last tests load deploy/dds/profiles_example.xml into real participants.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/rtps/flowcontrol/FlowControllerDescriptor.hpp>

#include "common/dds/dds_node.h"
#include "common/dds/participant_qos.h"
#include "common/dds/qos_presets.h"
#include "common/dds/qos_profiles.h"
#include "common/dds/typed_writer.h"
#include "idl/map_deltaPubSubTypes.h"
#include "tests/support/test_domain.h"

namespace murmur::dds {
namespace {
namespace fdds = eprosima::fastdds::dds;

const std::string kExample = std::string(MURMUR_SOURCE_DIR) + "/deploy/dds/profiles_example.xml";

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

bool hasController(const fdds::DomainParticipantQos& qos, const std::string& name) {
  return std::any_of(qos.flow_controllers().begin(), qos.flow_controllers().end(),
                     [&](const auto& c) { return c->name != nullptr && name == c->name; });
}

TEST(QosProfiles, KnowsEveryNameMurmurReads) {
  const std::vector<std::string> names = knownProfileNames();
  EXPECT_EQ(names.size(), 2U + 2U * 8U);
  for (const char* n : {"murmur.team.participant", "murmur.sim.participant", "murmur.map_delta.writer",
                        "murmur.telemetry.reader", "murmur.depth_frame.writer"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

TEST(QosProfiles, TheExampleFileIsUsableAndAMisspeltNameIsNamed) {
  EXPECT_TRUE(profileFileProblems(kExample).empty());
  const std::string bad = writeFile("murmur_profiles_misspelt.xml", R"(<?xml version="1.0"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <data_writer profile_name="murmur.map_deltas.writer"/>
  <data_reader profile_name="murmur.view_delta.reader"/>
</profiles></dds>)");
  const std::vector<std::string> problems = profileFileProblems(bad);
  ASSERT_EQ(problems.size(), 1U);
  EXPECT_NE(problems[0].find("'murmur.map_deltas.writer'"), std::string::npos) << problems[0];
  const std::string broken = writeFile("murmur_profiles_broken.xml", "<dds><profiles>");
  ASSERT_EQ(profileFileProblems(broken).size(), 1U);
  EXPECT_NE(profileFileProblems(broken)[0].find(broken), std::string::npos);
}

TEST(QosProfiles, TheFileNamesWhatTeamRefuses) {
  const std::string file = writeFile("murmur_profiles_team.xml", R"(<?xml version="1.0"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <data_writer profile_name="murmur.map_delta.writer"><qos><publishMode><kind>SYNCHRONOUS</kind></publishMode></qos></data_writer>
  <data_reader profile_name="murmur.view_delta.reader"><qos><data_sharing><kind>AUTOMATIC</kind></data_sharing></qos></data_reader>
  <data_writer profile_name="murmur.depth_frame.writer"><qos><publishMode><kind>SYNCHRONOUS</kind></publishMode></qos></data_writer>
</profiles></dds>)");
  const std::vector<std::string> problems = profileFileProblems(file);
  ASSERT_EQ(problems.size(), 2U);  // the SIM topic's writer may publish synchronously
  EXPECT_NE(problems[0].find("murmur.map_delta.writer': publishMode kind SYNCHRONOUS"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("murmur.view_delta.reader': data_sharing kind AUTOMATIC"), std::string::npos) << problems[1];
}

TEST(QosProfiles, AWriterProfileChangesWhatItSetsAndTeamKeepsItsRadio) {
  const DdsConfig config;
  const fdds::DataWriterQos murmur = writerQos(Topic::kMapDelta, config);
  fdds::DataWriterQos profile = fdds::DATAWRITER_QOS_DEFAULT;  // what Fast DDS fills for a profile...
  profile.history().depth = 512;                                // ...that sets only the history depth
  const fdds::DataWriterQos merged = mergeWriterProfile(Topic::kMapDelta, murmur, profile, fdds::DATAWRITER_QOS_DEFAULT, "p");
  EXPECT_EQ(merged.history().depth, 512);
  EXPECT_EQ(merged.reliability().kind, murmur.reliability().kind);
  EXPECT_EQ(merged.data_sharing().kind(), fdds::OFF);
  EXPECT_EQ(merged.publish_mode().kind, fdds::ASYNCHRONOUS_PUBLISH_MODE);
  EXPECT_EQ(std::string(merged.publish_mode().flow_controller_name), kTeamFlowController);
  EXPECT_EQ(merged.reliable_writer_qos().times.heartbeatPeriod, murmur.reliable_writer_qos().times.heartbeatPeriod);
}

TEST(QosProfiles, TeamRefusesDataSharingSynchronousPublishingAndAnotherController) {
  const DdsConfig config;
  const fdds::DataWriterQos murmur = writerQos(Topic::kViewDelta, config);
  const fdds::DataWriterQos& unset = fdds::DATAWRITER_QOS_DEFAULT;
  auto refusal = [&](const fdds::DataWriterQos& profile) -> std::string {
    try {
      mergeWriterProfile(Topic::kViewDelta, murmur, profile, unset, "murmur.view_delta.writer");
    } catch (const DdsError& e) {
      return e.what();
    }
    return "";
  };
  fdds::DataWriterQos sharing = unset;
  sharing.data_sharing().automatic();
  sharing.data_sharing().on("/dev/shm");
  EXPECT_NE(refusal(sharing).find("data_sharing"), std::string::npos) << refusal(sharing);
  EXPECT_NE(refusal(sharing).find("murmur.view_delta.writer"), std::string::npos);
  // SYNCHRONOUS is Fast DDS's default, so a profile saying it is told apart in the file
  // (TheFileNamesWhatTeamRefuses); here a profile leaving it out keeps murmur's asynchronous mode.
  fdds::DataWriterQos sync = unset;
  sync.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  EXPECT_EQ(refusal(sync), "");
  fdds::DataWriterQos other = unset;
  other.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
  other.publish_mode().flow_controller_name = "my_controller";
  EXPECT_NE(refusal(other).find("flow_controller_name"), std::string::npos) << refusal(other);
  // On SIM (shared memory between the simulator and the robot's own processes) data sharing is the user's.
  fdds::DataWriterQos sim = mergeWriterProfile(Topic::kDepthFrame, writerQos(Topic::kDepthFrame, config), sharing, unset, "s");
  EXPECT_EQ(sim.data_sharing().kind(), fdds::ON);
}

TEST(QosProfiles, AReaderProfileCannotShareMemoryOnTeam) {
  const fdds::DataReaderQos murmur = readerQos(Topic::kTelemetry, DdsConfig{});
  fdds::DataReaderQos profile = fdds::DATAREADER_QOS_DEFAULT;
  profile.data_sharing().on("/dev/shm");
  EXPECT_THROW(mergeReaderProfile(Topic::kTelemetry, murmur, profile, fdds::DATAREADER_QOS_DEFAULT, "r"), DdsError);
  fdds::DataReaderQos depth = fdds::DATAREADER_QOS_DEFAULT;
  depth.history().depth = 9;
  const fdds::DataReaderQos merged = mergeReaderProfile(Topic::kTelemetry, murmur, depth, fdds::DATAREADER_QOS_DEFAULT, "r");
  EXPECT_EQ(merged.history().depth, 9);
  EXPECT_EQ(merged.data_sharing().kind(), fdds::OFF);
  EXPECT_EQ(merged.reliability().kind, murmur.reliability().kind);
}

TEST(QosProfiles, AParticipantProfileKeepsTheFlowControllerPeersAndTransports) {
  DdsConfig config;
  config.team.initial_peers = {"10.1.0.2"};
  config.team.bandwidth_bytes_per_s = 4000;
  const fdds::DomainParticipantQos murmur = participantQos(Domain::kTeam, config, "robot_1");
  ASSERT_TRUE(hasController(murmur, kTeamFlowController));
  fdds::DomainParticipantQos profile = fdds::PARTICIPANT_QOS_DEFAULT;
  profile.wire_protocol().builtin.discovery_config.leaseDuration = eprosima::fastrtps::Duration_t(12, 0);
  auto extra = std::make_shared<eprosima::fastdds::rtps::FlowControllerDescriptor>();
  extra->name = "user_limit";
  profile.flow_controllers().push_back(extra);
  const fdds::DomainParticipantQos merged = mergeParticipantProfile(murmur, profile, fdds::PARTICIPANT_QOS_DEFAULT, "t");
  EXPECT_EQ(merged.wire_protocol().builtin.discovery_config.leaseDuration, eprosima::fastrtps::Duration_t(12, 0));
  EXPECT_EQ(merged.wire_protocol().builtin.initialPeersList, murmur.wire_protocol().builtin.initialPeersList);
  // A profile that sets neither the lease nor its announcement keeps murmur's pair.
  fdds::DomainParticipantQos peers_only = fdds::PARTICIPANT_QOS_DEFAULT;
  peers_only.wire_protocol().builtin.initialPeersList = murmur.wire_protocol().builtin.initialPeersList;
  peers_only.wire_protocol().participant_id = 7;
  const fdds::DomainParticipantQos kept = mergeParticipantProfile(murmur, peers_only, fdds::PARTICIPANT_QOS_DEFAULT, "t");
  EXPECT_EQ(kept.wire_protocol().participant_id, 7);
  EXPECT_EQ(kept.wire_protocol().builtin.discovery_config.leaseDuration,
            murmur.wire_protocol().builtin.discovery_config.leaseDuration);
  EXPECT_EQ(kept.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod,
            murmur.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod);
  EXPECT_FALSE(merged.transport().use_builtin_transports);
  EXPECT_EQ(merged.transport().user_transports.size(), murmur.transport().user_transports.size());
  EXPECT_TRUE(hasController(merged, kTeamFlowController));
  EXPECT_TRUE(hasController(merged, "user_limit"));
  fdds::DomainParticipantQos clash = fdds::PARTICIPANT_QOS_DEFAULT;
  auto same = std::make_shared<eprosima::fastdds::rtps::FlowControllerDescriptor>();
  same->name = kTeamFlowController;
  clash.flow_controllers().push_back(same);
  EXPECT_THROW(mergeParticipantProfile(murmur, clash, fdds::PARTICIPANT_QOS_DEFAULT, "t"), DdsError);
}

TEST(QosProfilesDds, TheExampleLoadsIntoATeamParticipantWhoseWritersStayOnTheRadio) {
  testing::TestDomains domains;
  DdsConfig config;
  config.sim_domain = domains.sim();
  config.team_domain = domains.team();
  config.team.bandwidth_bytes_per_s = 4000;
  config.profiles_file = kExample;
  DdsNode node(Domain::kTeam, config, "profiled");
  fdds::DomainParticipantQos qos;
  node.participant()->get_qos(qos);
  EXPECT_TRUE(hasController(qos, kTeamFlowController));
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.leaseDuration, eprosima::fastrtps::Duration_t(12, 0));
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod, eprosima::fastrtps::Duration_t(4, 0));
  const fdds::DataWriterQos writer = node.withWriterProfile(Topic::kMapDelta, writerQos(Topic::kMapDelta, config));
  EXPECT_EQ(writer.history().depth, 512);
  EXPECT_EQ(writer.reliable_writer_qos().times.heartbeatPeriod, eprosima::fastrtps::Duration_t(0, 200000000));
  EXPECT_EQ(writer.data_sharing().kind(), fdds::OFF);
  EXPECT_EQ(std::string(writer.publish_mode().flow_controller_name), kTeamFlowController);
  // Without a profile of their own, the other topics keep murmur's QoS exactly.
  EXPECT_EQ(node.withWriterProfile(Topic::kViewDelta, writerQos(Topic::kViewDelta, config)), writerQos(Topic::kViewDelta, config));
  // The writer exists: the flow controller it names is on the participant.
  TypedWriter<msg::MapDeltaPubSubType> map_writer(node, Topic::kMapDelta);
  SUCCEED();
}

TEST(QosProfilesDds, AMisspeltProfileNameStopsTheParticipant) {
  testing::TestDomains domains;
  DdsConfig config;
  config.sim_domain = domains.sim();
  config.team_domain = domains.team();
  config.profiles_file = writeFile("murmur_profiles_typo.xml", R"(<?xml version="1.0"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <participant profile_name="murmur.teams.participant"><rtps/></participant>
</profiles></dds>)");
  try {
    DdsNode node(Domain::kTeam, config, "typo");
    FAIL() << "a misspelt profile name was ignored";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("murmur.teams.participant"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace murmur::dds
