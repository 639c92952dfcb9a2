#pragma once

#include <string>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "common/dds/topics.h"

namespace murmur::dds {

/// Every profile name murmur reads from `dds.profiles_file`: "murmur.sim.participant",
/// "murmur.team.participant" and "murmur.<topic>.writer" / ".reader" of every topic.
std::vector<std::string> knownProfileNames();

/// What makes a Fast DDS XML profiles file unusable for murmur: unreadable, not XML, or a
/// participant, data_writer or data_reader profile whose name murmur never reads (a misspelt
/// name would be ignored otherwise). Empty when the file is usable.
std::vector<std::string> profileFileProblems(const std::string& file);

/// Profiles that set nothing, loaded with every profiles file: what Fast DDS gives for a policy a
/// profile leaves out (the `unset` arguments below).
inline constexpr const char* kUnsetParticipantProfile = "murmur.unset.participant";
inline constexpr const char* kUnsetWriterProfile = "murmur.unset.writer";
inline constexpr const char* kUnsetReaderProfile = "murmur.unset.reader";
/// The XML that defines them.
std::string unsetProfilesXml();

/// A user's profile merged over murmur's QoS: each policy the profile sets (one that differs
/// from `unset`, what a profile setting nothing gives) replaces murmur's, the others stay murmur's. On TEAM, a radio
/// link, a profile may not turn on data sharing, publish synchronously or name another flow
/// controller: DdsError names the profile and the key.
eprosima::fastdds::dds::DataWriterQos mergeWriterProfile(Topic topic, eprosima::fastdds::dds::DataWriterQos murmur,
                                                          const eprosima::fastdds::dds::DataWriterQos& profile,
                                                          const eprosima::fastdds::dds::DataWriterQos& unset,
                                                          const std::string& profile_name);
eprosima::fastdds::dds::DataReaderQos mergeReaderProfile(Topic topic, eprosima::fastdds::dds::DataReaderQos murmur,
                                                          const eprosima::fastdds::dds::DataReaderQos& profile,
                                                          const eprosima::fastdds::dds::DataReaderQos& unset,
                                                          const std::string& profile_name);
/// The same for a participant: the profile's user data, allocation, properties, transports and
/// wire protocol over murmur's (murmur's initial peers, and its lease with its announcement
/// period, stay where the profile sets none); murmur's flow controllers stay, the profile's are added. DdsError if the profile
/// defines a flow controller with the name of murmur's TEAM limit.
eprosima::fastdds::dds::DomainParticipantQos mergeParticipantProfile(eprosima::fastdds::dds::DomainParticipantQos murmur,
                                                                     const eprosima::fastdds::dds::DomainParticipantQos& profile,
                                                                     const eprosima::fastdds::dds::DomainParticipantQos& unset,
                                                                     const std::string& profile_name);

}  // namespace murmur::dds
