#pragma once

#include <string>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "common/dds/dds_config.h"
#include "common/dds/topics.h"

namespace murmur::dds {

/// Name of the flow controller every TEAM participant carries.
inline constexpr const char* kTeamFlowController = "murmur_team_limit";

/// Built-in writer QoS of a topic (reliability, durability, history, resource limits,
/// publish mode). A Fast DDS XML profile named `writerProfileName(topic)` replaces it.
eprosima::fastdds::dds::DataWriterQos writerQos(Topic topic, const DdsConfig& config);
/// Built-in reader QoS of a topic; a profile named `readerProfileName(topic)` replaces it.
eprosima::fastdds::dds::DataReaderQos readerQos(Topic topic, const DdsConfig& config);

/// "murmur.<label>.writer" / "murmur.<label>.reader".
std::string writerProfileName(Topic topic);
std::string readerProfileName(Topic topic);

}  // namespace murmur::dds
