#include "common/dds/qos_presets.h"

namespace murmur::dds {

namespace fdds = eprosima::fastdds::dds;

Domain domainOf(Topic topic) {
  switch (topic) {
    case Topic::kClock:
    case Topic::kAck:
    case Topic::kDepthFrame:
    case Topic::kTrajectoryCmd: return Domain::kSim;
    default: return Domain::kTeam;
  }
}

const char* topicLabel(Topic topic) {
  switch (topic) {
    case Topic::kClock: return "clock";
    case Topic::kAck: return "ack";
    case Topic::kDepthFrame: return "depth_frame";
    case Topic::kTrajectoryCmd: return "trajectory_cmd";
    case Topic::kMapDelta: return "map_delta";
    case Topic::kViewDelta: return "view_delta";
    case Topic::kPointDelta: return "point_delta";
    case Topic::kTelemetry: return "telemetry";
  }
  return "unknown";
}

bool isPerRobot(Topic topic) { return topic == Topic::kDepthFrame || topic == Topic::kTrajectoryCmd; }

std::string topicName(Topic topic, int robot) {
  const std::string domain = domainOf(topic) == Domain::kSim ? "murmur/sim/" : "murmur/team/";
  if (isPerRobot(topic)) return domain + "r" + std::to_string(robot) + "/" + topicLabel(topic);
  return domain + topicLabel(topic);
}

std::string writerProfileName(Topic topic) { return std::string("murmur.") + topicLabel(topic) + ".writer"; }
std::string readerProfileName(Topic topic) { return std::string("murmur.") + topicLabel(topic) + ".reader"; }

namespace {

struct Preset {
  bool reliable;
  bool transient_local;
  int depth;  ///< KEEP_LAST depth; history is never KEEP_ALL (unbounded above a flow limit)
  bool dynamic_memory;  ///< large or variable samples: allocate per sample, not max size up front
};

Preset presetOf(Topic topic) {
  switch (topic) {
    case Topic::kClock: return {true, true, 1, false};
    case Topic::kAck: return {true, false, 256, false};
    case Topic::kDepthFrame: return {true, false, 2, true};
    case Topic::kTrajectoryCmd: return {true, false, 4, true};
    case Topic::kMapDelta: return {true, false, 256, true};
    case Topic::kViewDelta: return {true, false, 64, true};
    case Topic::kPointDelta: return {true, false, 256, true};
    case Topic::kTelemetry: return {false, false, 1, false};
  }
  return {true, false, 1, false};
}

template <class Qos>
void applyCommon(Qos& qos, const Preset& p) {
  qos.reliability().kind = p.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = p.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = p.depth;
  qos.resource_limits().max_samples = std::max(p.depth, 1) * 4;
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = std::max(p.depth, 1);
  qos.endpoint().history_memory_policy = p.dynamic_memory ? eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE
                                                          : eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

}  // namespace

fdds::DataWriterQos writerQos(Topic topic, const DdsConfig& config) {
  const Preset p = presetOf(topic);
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  applyCommon(qos, p);
  // TEAM traffic models a radio: it must cross the transport (and its flow controller),
  // never a shared-memory shortcut between processes on the same host.
  if (domainOf(topic) == Domain::kTeam) qos.data_sharing().off();
  if (p.reliable) {
    const auto hb_ms = static_cast<std::uint32_t>(config.team.heartbeat_period_ms);
    qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(static_cast<int32_t>(hb_ms / 1000), (hb_ms % 1000) * 1000000U);
  }
  if (domainOf(topic) == Domain::kTeam) {
    // Flow controllers need asynchronous publication (create_datawriter fails otherwise).
    qos.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
    qos.publish_mode().flow_controller_name = kTeamFlowController;
  }
  return qos;
}

fdds::DataReaderQos readerQos(Topic topic, const DdsConfig& /*config*/) {
  const Preset p = presetOf(topic);
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  applyCommon(qos, p);
  if (domainOf(topic) == Domain::kTeam) qos.data_sharing().off();
  return qos;
}

}  // namespace murmur::dds
