#include "common/dds/qos_profiles.h"

#include <algorithm>
#include <set>

#include <fastdds/rtps/flowcontrol/FlowControllerConsts.hpp>
#include <tinyxml2.h>

#include "common/dds/dds_node.h"
#include "common/dds/qos_presets.h"

namespace murmur::dds {
namespace fdds = eprosima::fastdds::dds;

namespace {

constexpr Topic kTopics[] = {Topic::kClock,    Topic::kAck,       Topic::kDepthFrame, Topic::kTrajectoryCmd,
                             Topic::kMapDelta, Topic::kViewDelta, Topic::kPointDelta, Topic::kTelemetry};

/// `to` takes `from`'s value of a policy when the profile set it (it differs from the default).
template <class T>
void takeIfSet(T& to, const T& from, const T& default_value) {
  if (!(from == default_value)) to = from;
}

/// The policies writers and readers both have, each taken from the profile when it set it.
template <class Qos>
void takeEndpointPolicies(Qos& q, const Qos& p, const Qos& d) {
  takeIfSet(q.durability(), p.durability(), d.durability());
  takeIfSet(q.durability_service(), p.durability_service(), d.durability_service());
  takeIfSet(q.deadline(), p.deadline(), d.deadline());
  takeIfSet(q.latency_budget(), p.latency_budget(), d.latency_budget());
  takeIfSet(q.liveliness(), p.liveliness(), d.liveliness());
  takeIfSet(q.reliability(), p.reliability(), d.reliability());
  takeIfSet(q.destination_order(), p.destination_order(), d.destination_order());
  takeIfSet(q.history(), p.history(), d.history());
  takeIfSet(q.resource_limits(), p.resource_limits(), d.resource_limits());
  takeIfSet(q.lifespan(), p.lifespan(), d.lifespan());
  takeIfSet(q.user_data(), p.user_data(), d.user_data());
  takeIfSet(q.ownership(), p.ownership(), d.ownership());
  takeIfSet(q.properties(), p.properties(), d.properties());
  takeIfSet(q.endpoint(), p.endpoint(), d.endpoint());
}

/// Every element named `tag` below `node`, depth first.
void collect(const tinyxml2::XMLElement* node, const char* tag, std::vector<const tinyxml2::XMLElement*>& out) {
  for (const tinyxml2::XMLElement* e = node->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    if (std::string(e->Name()) == tag) out.push_back(e);
    collect(e, tag, out);
  }
}

/// The text of `element`'s child `tag`, "" if none.
std::string childText(const tinyxml2::XMLElement* element, const char* tag) {
  const tinyxml2::XMLElement* child = element->FirstChildElement(tag);
  return child != nullptr && child->GetText() != nullptr ? child->GetText() : "";
}

/// What a TEAM writer or reader profile may not say explicitly (what it leaves out is murmur's):
/// synchronous publishing, data sharing other than OFF.
std::vector<std::string> teamEndpointProblems(const tinyxml2::XMLElement* profile, const std::string& name) {
  std::vector<std::string> problems;
  bool team = false;
  for (const Topic topic : kTopics)
    if (domainOf(topic) == Domain::kTeam && (name == writerProfileName(topic) || name == readerProfileName(topic))) team = true;
  if (!team) return problems;
  std::vector<const tinyxml2::XMLElement*> found;
  collect(profile, "publishMode", found);
  for (const tinyxml2::XMLElement* e : found)
    if (childText(e, "kind") == "SYNCHRONOUS")
      problems.push_back("profile '" + name + "': publishMode kind SYNCHRONOUS: TEAM publishes asynchronously (its flow "
                         "controller needs it)");
  found.clear();
  collect(profile, "data_sharing", found);
  for (const tinyxml2::XMLElement* e : found)
    if (const std::string kind = childText(e, "kind"); !kind.empty() && kind != "OFF")
      problems.push_back("profile '" + name + "': data_sharing kind " + kind +
                         ": TEAM never shares memory (it would bypass the radio and its flow controller)");
  return problems;
}

[[noreturn]] void refuse(const std::string& profile_name, const std::string& key, const std::string& why) {
  throw DdsError("Fast DDS profile '" + profile_name + "': " + key + " " + why);
}

}  // namespace

std::vector<std::string> knownProfileNames() {
  std::vector<std::string> names = {"murmur.sim.participant", "murmur.team.participant"};
  for (const Topic topic : kTopics) {
    names.push_back(writerProfileName(topic));
    names.push_back(readerProfileName(topic));
  }
  return names;
}

std::string unsetProfilesXml() {
  return std::string(R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <participant profile_name=")") + kUnsetParticipantProfile + R"("><rtps/></participant>
  <data_writer profile_name=")" + kUnsetWriterProfile + R"("/>
  <data_reader profile_name=")" + kUnsetReaderProfile + R"("/>
</profiles></dds>
)";
}

std::vector<std::string> profileFileProblems(const std::string& file) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS)
    return {"cannot read '" + file + "' as XML: " + (doc.ErrorStr() != nullptr ? doc.ErrorStr() : "unknown error")};
  const std::vector<std::string> known = knownProfileNames();
  const std::set<std::string> names(known.begin(), known.end());
  std::vector<std::string> problems;
  for (const char* tag : {"participant", "data_writer", "data_reader"}) {
    std::vector<const tinyxml2::XMLElement*> elements;
    collect(doc.RootElement(), tag, elements);
    for (const tinyxml2::XMLElement* e : elements) {
      const char* name = e->Attribute("profile_name");
      if (name == nullptr) continue;
      if (names.count(name) > 0) {
        for (const std::string& p : teamEndpointProblems(e, name)) problems.push_back("'" + file + "': " + p);
        continue;
      }
      problems.push_back("'" + file + "': " + tag + " profile '" + name +
                         "' is not one murmur reads (participants: murmur.sim.participant, murmur.team.participant; "
                         "endpoints: murmur.<topic>.writer or .reader, topic one of clock, ack, depth_frame, "
                         "trajectory_cmd, map_delta, view_delta, point_delta, telemetry)");
    }
  }
  return problems;
}

fdds::DataWriterQos mergeWriterProfile(Topic topic, fdds::DataWriterQos q, const fdds::DataWriterQos& p,
                                       const fdds::DataWriterQos& d, const std::string& profile_name) {
  takeEndpointPolicies(q, p, d);
  takeIfSet(q.transport_priority(), p.transport_priority(), d.transport_priority());
  takeIfSet(q.ownership_strength(), p.ownership_strength(), d.ownership_strength());
  takeIfSet(q.writer_data_lifecycle(), p.writer_data_lifecycle(), d.writer_data_lifecycle());
  takeIfSet(q.representation(), p.representation(), d.representation());
  takeIfSet(q.reliable_writer_qos(), p.reliable_writer_qos(), d.reliable_writer_qos());
  takeIfSet(q.writer_resource_limits(), p.writer_resource_limits(), d.writer_resource_limits());
  if (domainOf(topic) == Domain::kTeam) {
    if (!(p.data_sharing() == d.data_sharing()) && p.data_sharing().kind() != fdds::OFF)
      refuse(profile_name, "data_sharing", "must stay off on TEAM: shared memory would bypass the radio and its flow controller");
    if (!(p.publish_mode() == d.publish_mode())) {
      if (p.publish_mode().kind != fdds::ASYNCHRONOUS_PUBLISH_MODE)
        refuse(profile_name, "publish_mode", "must stay ASYNCHRONOUS on TEAM: the flow controller needs asynchronous publication");
      if (p.publish_mode().flow_controller_name != nullptr && std::string(p.publish_mode().flow_controller_name) != kTeamFlowController &&
          std::string(p.publish_mode().flow_controller_name) != eprosima::fastdds::rtps::FASTDDS_FLOW_CONTROLLER_DEFAULT)
        refuse(profile_name, "publish_mode.flow_controller_name",
               std::string("must stay ") + kTeamFlowController + " on TEAM (dds.team.bandwidth_bytes_per_s sets it)");
    }
  } else {
    takeIfSet(q.data_sharing(), p.data_sharing(), d.data_sharing());
    takeIfSet(q.publish_mode(), p.publish_mode(), d.publish_mode());
  }
  return q;
}

fdds::DataReaderQos mergeReaderProfile(Topic topic, fdds::DataReaderQos q, const fdds::DataReaderQos& p,
                                       const fdds::DataReaderQos& d, const std::string& profile_name) {
  takeEndpointPolicies(q, p, d);
  takeIfSet(q.time_based_filter(), p.time_based_filter(), d.time_based_filter());
  takeIfSet(q.reader_data_lifecycle(), p.reader_data_lifecycle(), d.reader_data_lifecycle());
  takeIfSet(q.reliable_reader_qos(), p.reliable_reader_qos(), d.reliable_reader_qos());
  takeIfSet(q.type_consistency(), p.type_consistency(), d.type_consistency());
  takeIfSet(q.reader_resource_limits(), p.reader_resource_limits(), d.reader_resource_limits());
  if (domainOf(topic) == Domain::kTeam) {
    if (!(p.data_sharing() == d.data_sharing()) && p.data_sharing().kind() != fdds::OFF)
      refuse(profile_name, "data_sharing", "must stay off on TEAM: shared memory would bypass the radio");
  } else {
    takeIfSet(q.data_sharing(), p.data_sharing(), d.data_sharing());
  }
  return q;
}

fdds::DomainParticipantQos mergeParticipantProfile(fdds::DomainParticipantQos q, const fdds::DomainParticipantQos& p,
                                                   const fdds::DomainParticipantQos& d, const std::string& profile_name) {
  takeIfSet(q.user_data(), p.user_data(), d.user_data());
  takeIfSet(q.entity_factory(), p.entity_factory(), d.entity_factory());
  takeIfSet(q.allocation(), p.allocation(), d.allocation());
  takeIfSet(q.properties(), p.properties(), d.properties());
  takeIfSet(q.transport(), p.transport(), d.transport());
  if (!(p.wire_protocol() == d.wire_protocol())) {
    fdds::WireProtocolConfigQos wire = p.wire_protocol();
    auto& builtin = wire.builtin;
    const auto& ours = q.wire_protocol().builtin;
    if (builtin.initialPeersList.empty()) builtin.initialPeersList = ours.initialPeersList;
    if (wire.default_multicast_locator_list.empty()) wire.default_multicast_locator_list = q.wire_protocol().default_multicast_locator_list;
    // The lease and its announcement period go together (the lease must be the longer).
    const auto& unset_discovery = d.wire_protocol().builtin.discovery_config;
    if (builtin.discovery_config.leaseDuration == unset_discovery.leaseDuration &&
        builtin.discovery_config.leaseDuration_announcementperiod == unset_discovery.leaseDuration_announcementperiod) {
      builtin.discovery_config.leaseDuration = ours.discovery_config.leaseDuration;
      builtin.discovery_config.leaseDuration_announcementperiod = ours.discovery_config.leaseDuration_announcementperiod;
    }
    q.wire_protocol() = wire;
  }
  for (const auto& controller : p.flow_controllers()) {
    if (controller->name != nullptr && std::string(controller->name) == kTeamFlowController)
      refuse(profile_name, std::string("flow controller '") + kTeamFlowController + "'",
             "is murmur's TEAM limit (dds.team.bandwidth_bytes_per_s sets it); give yours another name");
    q.flow_controllers().push_back(controller);
  }
  return q;
}

}  // namespace murmur::dds
