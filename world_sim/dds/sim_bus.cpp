#include "world_sim/dds/sim_bus.h"

#include <chrono>

namespace murmur::world_sim {

SimBus::SimBus(const dds::DdsConfig& config)
    : node_(dds::Domain::kSim, config, "world_sim"),
      clock_writer_(node_, dds::Topic::kClock),
      ack_reader_(node_, dds::Topic::kAck, 4096) {}

bool SimBus::publishClock(std::uint32_t tick, std::uint64_t stamp_ns, bool camera_tick, bool final_tick,
                          const std::vector<std::uint16_t>& live_robots) {
  msg::Clock clock;
  clock.tick(tick);
  clock.stamp_ns(stamp_ns);
  clock.camera_tick(camera_tick);
  clock.final_tick(final_tick);
  clock.live_robots(live_robots);
  return clock_writer_.write(clock);
}

std::optional<AckEvent> SimBus::nextAck(int timeout_ms) {
  auto received = ack_reader_.queue().popFor(std::chrono::milliseconds(timeout_ms));
  if (!received) return std::nullopt;
  const msg::Ack& ack = received->message;
  AckEvent event{};
  switch (ack.status()) {
    case msg::ACK_OK: event.kind = AckEvent::Kind::kAck; break;
    case msg::ACK_HELLO: event.kind = AckEvent::Kind::kHello; break;
    case msg::ACK_FRAME_MISSING: event.kind = AckEvent::Kind::kFrameMissing; break;
    case msg::ACK_BYE: event.kind = AckEvent::Kind::kBye; break;
    default: return std::nullopt;  // unknown status from a newer peer: ignore
  }
  event.robot = ack.robot();
  event.incarnation = ack.incarnation();
  event.tick = ack.tick();
  event.cmd_seq = ack.cmd_seq();
  return event;
}

}  // namespace murmur::world_sim
