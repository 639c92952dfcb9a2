#include "common/dds/participant_qos.h"

#include <memory>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/flowcontrol/FlowControllerDescriptor.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "common/dds/dds_node.h"
#include "common/dds/qos_presets.h"
#include "common/dds/qos_profiles.h"

namespace murmur::dds {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;

namespace {

void addPeers(fdds::DomainParticipantQos& qos, const std::vector<std::string>& peers) {
  for (const std::string& peer : peers) {
    frtps::Locator_t locator;
    const auto colon = peer.find(':');
    frtps::IPLocator::setIPv4(locator, peer.substr(0, colon));
    // Without a port Fast DDS probes the well-known ports of participant ids
    // 0..maxInitialPeersRange-1 on that host.
    if (colon != std::string::npos) locator.port = static_cast<std::uint32_t>(std::stoi(peer.substr(colon + 1)));
    qos.wire_protocol().builtin.initialPeersList.push_back(locator);
  }
}

void setLease(fdds::DomainParticipantQos& qos, double lease_s) {
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = eprosima::fastrtps::Duration_t(lease_s);
  discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(lease_s / 4.0);
}

}  // namespace

FlowBudget flowBudget(const TeamTransportConfig& team) {
  if (team.bandwidth_bytes_per_s <= 0) return {static_cast<std::uint64_t>(team.flow_period_ms), 0};  // 0 = no limit
  // The controller sends whole datagrams while they fit in the period's budget, so a budget
  // that is not a multiple of the datagram size wastes the remainder every period (measured:
  // 2000 B per 100 ms with 1400 B datagrams gave 12.7 kB/s of a 20 kB/s cap). Stretch the
  // period to the smallest whole number of datagrams at the configured rate.
  const std::int64_t datagram = team.max_message_size_bytes;
  const std::int64_t rate = team.bandwidth_bytes_per_s;
  std::int64_t datagrams = std::max<std::int64_t>(1, (rate * team.flow_period_ms / 1000) / datagram);
  const std::int64_t period_ms = std::max<std::int64_t>(1, (datagrams * datagram * 1000 + rate / 2) / rate);
  return {static_cast<std::uint64_t>(period_ms), static_cast<std::int32_t>(rate * period_ms / 1000)};
}

namespace {

/// murmur's participant QoS, before any user profile.
fdds::DomainParticipantQos murmurQos(Domain domain, const DdsConfig& config, const std::string& name) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name(name);
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->maxInitialPeersRange = static_cast<std::uint32_t>(config.max_participants_per_host);
  if (domain == Domain::kSim) {
    // The on-board bus: shared memory for data (/dev/shm is shared across network
    // namespaces), UDP only on the configured addresses for discovery.
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(static_cast<std::uint32_t>(config.sim_shm_segment_bytes));
    shm->max_message_size(static_cast<std::uint32_t>(config.sim_shm_segment_bytes / 2));
    for (const std::string& address : config.sim.interfaces) udp->interfaceWhiteList.push_back(address);
    qos.transport().user_transports.push_back(shm);
    qos.transport().user_transports.push_back(udp);
    addPeers(qos, config.sim.initial_peers);
    setLease(qos, 2.0);
  } else {
    udp->maxMessageSize = static_cast<std::uint32_t>(config.team.max_message_size_bytes);
    for (const std::string& address : config.team.interfaces) udp->interfaceWhiteList.push_back(address);
    qos.transport().user_transports.push_back(udp);
    addPeers(qos, config.team.initial_peers);
    if (!config.team.data_multicast.empty()) {
      // Fast DDS's user multicast port for the domain (PB + DG * domain + d2).
      frtps::Locator_t group;
      frtps::IPLocator::setIPv4(group, config.team.data_multicast);
      group.port = static_cast<std::uint32_t>(7400 + 250 * config.team_domain + 1);
      qos.wire_protocol().default_multicast_locator_list.push_back(group);
    }
    setLease(qos, config.team.lease_duration_s);
    auto limiter = std::make_shared<eprosima::fastdds::rtps::FlowControllerDescriptor>();
    limiter->name = kTeamFlowController;
    limiter->scheduler = eprosima::fastdds::rtps::FlowControllerSchedulerPolicy::FIFO;
    const FlowBudget budget = flowBudget(config.team);
    limiter->period_ms = budget.period_ms;
    limiter->max_bytes_per_period = budget.bytes_per_period;
    qos.flow_controllers().push_back(limiter);
  }
  return qos;
}

}  // namespace

fdds::DomainParticipantQos participantQos(Domain domain, const DdsConfig& config, const std::string& name) {
  fdds::DomainParticipantQos qos = murmurQos(domain, config, name);
  if (config.profiles_file.empty()) return qos;
  const std::string profile_name = domain == Domain::kSim ? "murmur.sim.participant" : "murmur.team.participant";
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos profile;
  fdds::DomainParticipantQos unset;
  if (factory->get_participant_qos_from_profile(profile_name, profile) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK ||
      factory->get_participant_qos_from_profile(kUnsetParticipantProfile, unset) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    return qos;
  profile.name(name);
  unset.name(name);
  return mergeParticipantProfile(qos, profile, unset, profile_name);
}

}  // namespace murmur::dds
