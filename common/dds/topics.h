#pragma once

#include <string>

namespace murmur::dds {

/// The two DDS domains (docs/architecture.md).
enum class Domain { kSim, kTeam };

/// Every topic of the system. Names and QoS live in one place (qos_presets.cpp).
enum class Topic {
  kClock,          ///< SIM, world_sim -> all: tick k (murmur::msg::Clock)
  kAck,            ///< SIM, robot -> world_sim (murmur::msg::Ack)
  kDepthFrame,     ///< SIM, world_sim -> robot K (one topic per robot)
  kTrajectoryCmd,  ///< SIM, robot K -> world_sim (one topic per robot)
  kMapDelta,       ///< TEAM, robot <-> robot
  kViewDelta,      ///< TEAM, robot <-> robot
  kPointDelta,     ///< TEAM, robot <-> robot, baseline E2 only
  kTelemetry,      ///< TEAM, robot -> monitor
};

/// Domain a topic lives on.
Domain domainOf(Topic topic);
/// DDS topic name; per-robot topics need the robot id (1..N), others ignore it.
std::string topicName(Topic topic, int robot = 0);
/// Short label for tables and CSVs ("map_delta").
const char* topicLabel(Topic topic);
/// True for topics that exist once per robot.
bool isPerRobot(Topic topic);

}  // namespace murmur::dds
