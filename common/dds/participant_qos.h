#pragma once

#include <cstdint>
#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "common/dds/dds_config.h"
#include "common/dds/topics.h"

namespace murmur::dds {

/// A flow controller's budget: bytes_per_period every period_ms (0 bytes = unlimited).
struct FlowBudget {
  std::uint64_t period_ms;
  std::int32_t bytes_per_period;
};

/// The TEAM flow controller's budget for a bandwidth cap: the period is the configured one,
/// stretched so that a whole number of datagrams fits in it (the average rate stays the cap).
FlowBudget flowBudget(const TeamTransportConfig& team);

/// Participant QoS for a domain: transports, discovery peers, lease and (TEAM) the flow
/// controller. A profile named "murmur.sim.participant" / "murmur.team.participant" in the
/// configured XML file replaces it. Throws DdsError for unusable settings.
eprosima::fastdds::dds::DomainParticipantQos participantQos(Domain domain, const DdsConfig& config, const std::string& name);

}  // namespace murmur::dds
