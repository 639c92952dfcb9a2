#pragma once

#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "common/dds/dds_config.h"
#include "common/dds/topics.h"

namespace murmur::dds {

/// Participant QoS for a domain: transports, discovery peers, lease and (TEAM) the flow
/// controller. A profile named "murmur.sim.participant" / "murmur.team.participant" in the
/// configured XML file replaces it. Throws DdsError for unusable settings.
eprosima::fastdds::dds::DomainParticipantQos participantQos(Domain domain, const DdsConfig& config, const std::string& name);

}  // namespace murmur::dds
