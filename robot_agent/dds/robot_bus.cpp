#include "robot_agent/dds/robot_bus.h"

#include <algorithm>
#include <chrono>
#include <string>

namespace murmur::robot_agent {

RobotBus::RobotBus(const dds::DdsConfig& config, std::uint16_t robot, std::uint16_t incarnation)
    : robot_(robot),
      incarnation_(incarnation),
      sim_(dds::Domain::kSim, config, "robot_" + std::to_string(robot) + "_sim"),
      team_(dds::Domain::kTeam, config, "robot_" + std::to_string(robot)),
      clock_reader_(sim_, dds::Topic::kClock, 16),
      ack_writer_(sim_, dds::Topic::kAck),
      telemetry_writer_(team_, dds::Topic::kTelemetry) {}

std::optional<TickEvent> RobotBus::nextTick(int timeout_ms) {
  auto received = clock_reader_.queue().popFor(std::chrono::milliseconds(timeout_ms));
  if (!received) return std::nullopt;
  const msg::Clock& clock = received->message;
  TickEvent tick;
  tick.tick = clock.tick();
  tick.stamp_ns = clock.stamp_ns();
  tick.camera_tick = clock.camera_tick();
  tick.final_tick = clock.final_tick();
  const auto& live = clock.live_robots();
  tick.includes_me = std::find(live.begin(), live.end(), robot_) != live.end();
  return tick;
}

void RobotBus::sendAckStatus(std::uint32_t tick, msg::AckStatus status) {
  msg::Ack ack;
  ack.robot(robot_);
  ack.incarnation(incarnation_);
  ack.tick(tick);
  ack.cmd_seq(0);
  ack.status(status);
  ack_writer_.write(ack);
}

void RobotBus::sendHello() { sendAckStatus(0, msg::ACK_HELLO); }
void RobotBus::sendAck(std::uint32_t tick) { sendAckStatus(tick, msg::ACK_OK); }
void RobotBus::sendBye(std::uint32_t tick) { sendAckStatus(tick, msg::ACK_BYE); }

void RobotBus::publishTelemetry(msg::Telemetry telemetry) {
  const dds::WriterStats own = telemetry_writer_.stats();
  telemetry.telemetry_samples(own.samples + 1);
  telemetry.telemetry_bytes(own.payload_bytes + telemetry_writer_.serializedSize(telemetry));
  telemetry_writer_.write(telemetry);
}

}  // namespace murmur::robot_agent
