#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "common/dds/dds_node.h"
#include "common/dds/typed_reader.h"
#include "common/dds/typed_writer.h"
#include "idl/clockPubSubTypes.h"
#include "idl/telemetryPubSubTypes.h"

namespace murmur::robot_agent {

/// A tick as the robot sees it, converted from murmur::msg::Clock.
struct TickEvent {
  std::uint32_t tick = 0;
  std::uint64_t stamp_ns = 0;
  bool camera_tick = false;
  bool final_tick = false;
  bool includes_me = false;  ///< world_sim waits for this robot at this tick
};

/// A robot's two DDS participants (SIM: its sensors and motors; TEAM: its radio) and their
/// endpoints. Thin adapter: converts between messages and plain values.
class RobotBus {
 public:
  /// Creates both participants and endpoints. Throws dds::DdsError.
  RobotBus(const dds::DdsConfig& config, std::uint16_t robot, std::uint16_t incarnation);

  /// Next tick, waiting at most `timeout_ms`.
  std::optional<TickEvent> nextTick(int timeout_ms);
  void sendHello();
  void sendAck(std::uint32_t tick);
  void sendBye(std::uint32_t tick);
  /// Publishes telemetry (best effort); the byte counters of this bus's writers are filled in.
  void publishTelemetry(msg::Telemetry telemetry);

  /// Traffic this robot produced on TEAM so far.
  dds::WriterStats telemetryStats() const { return telemetry_writer_.stats(); }

 private:
  void sendAckStatus(std::uint32_t tick, msg::AckStatus status);

  std::uint16_t robot_;
  std::uint16_t incarnation_;
  dds::DdsNode sim_;
  dds::DdsNode team_;
  dds::TypedReader<msg::ClockPubSubType> clock_reader_;
  dds::TypedWriter<msg::AckPubSubType> ack_writer_;
  dds::TypedWriter<msg::TelemetryPubSubType> telemetry_writer_;
};

}  // namespace murmur::robot_agent
