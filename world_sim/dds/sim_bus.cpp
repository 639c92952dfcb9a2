#include "world_sim/dds/sim_bus.h"

#include "common/dds/pose_conversion.h"

#include <chrono>
#include <cmath>

namespace murmur::world_sim {
namespace {

constexpr double kMaxSegmentDuration_s = 60.0;

template <std::size_t N>
bool finite(const std::array<float, N>& values) {
  for (float v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

SimBus::SimBus(const dds::DdsConfig& config, int robots)
    : node_(dds::Domain::kSim, config, "world_sim"),
      clock_writer_(node_, dds::Topic::kClock),
      ack_reader_(node_, dds::Topic::kAck, 4096) {
  for (int r = 1; r <= robots; ++r) {
    const auto robot = static_cast<std::uint16_t>(r);
    frame_writers_[robot] = std::make_unique<dds::TypedWriter<msg::DepthFramePubSubType>>(node_, dds::Topic::kDepthFrame, r);
    cmd_readers_[robot] = std::make_unique<dds::TypedReader<msg::TrajectoryCmdPubSubType>>(node_, dds::Topic::kTrajectoryCmd, 64, r);
  }
}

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

bool SimBus::publishFrame(const FrameOut& frame) {
  auto it = frame_writers_.find(frame.robot);
  if (it == frame_writers_.end()) return false;
  msg::DepthFrame& m = frame_msg_;
  m.robot(frame.robot);
  m.camera(0);
  m.tick(frame.tick);
  m.stamp_ns(frame.stamp_ns);
  m.T_W_B(dds::toPose(frame.T_W_B));
  const sensor::PinholeCamera& camera = frame.image.camera;
  m.T_W_C(dds::toPose(frame.image.T_W_C));
  m.fx(static_cast<float>(camera.fx));
  m.fy(static_cast<float>(camera.fy));
  m.cx(static_cast<float>(camera.cx));
  m.cy(static_cast<float>(camera.cy));
  m.max_range_m(static_cast<float>(camera.max_range_m));
  m.width(static_cast<std::uint16_t>(camera.width));
  m.height(static_cast<std::uint16_t>(camera.height));
  m.depth_mm().assign(frame.image.depth_mm.begin(), frame.image.depth_mm.end());
  return it->second->write(m);
}

std::optional<AckEvent> SimBus::nextAck(int timeout_ms) {
  auto received = ack_reader_.queue().popFor(std::chrono::milliseconds(timeout_ms));
  if (!received) return std::nullopt;
  const msg::Ack& ack = received->message;
  AckEvent event{};
  switch (ack.status()) {
    case msg::ACK_OK: event.kind = AckEvent::Kind::kAck; break;
    case msg::ACK_DONE: event.kind = AckEvent::Kind::kAck; event.done = true; break;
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

std::optional<CommandEvent> SimBus::convert(const msg::TrajectoryCmd& cmd, std::uint16_t topic_robot) {
  auto reject = [&](const std::string& why) -> std::optional<CommandEvent> {
    ++rejected_commands_;
    last_rejection_ = "robot " + std::to_string(topic_robot) + " command " + std::to_string(cmd.seq()) + ": " + why;
    return std::nullopt;
  };
  if (cmd.robot() != topic_robot) return reject("robot field " + std::to_string(cmd.robot()) + " on another robot's topic");
  std::vector<motion::PolySegment> segments;
  for (const msg::PolySegment& s : cmd.segments()) {
    if (!std::isfinite(s.duration_s()) || s.duration_s() < 0.0F || s.duration_s() > kMaxSegmentDuration_s)
      return reject("segment duration out of [0, 60] s");
    if (!finite(s.cx()) || !finite(s.cy()) || !finite(s.cz()) || !finite(s.cyaw())) return reject("non-finite coefficient");
    motion::PolySegment seg;
    seg.duration_s = s.duration_s();
    for (std::size_t k = 0; k < 6; ++k) {
      seg.coeffs[0][k] = s.cx()[k];
      seg.coeffs[1][k] = s.cy()[k];
      seg.coeffs[2][k] = s.cz()[k];
      seg.coeffs[3][k] = s.cyaw()[k];
    }
    segments.push_back(seg);
  }
  return CommandEvent{topic_robot, cmd.seq(), motion::PolyTrajectory(static_cast<double>(cmd.start_stamp_ns()) * 1e-9, std::move(segments))};
}

std::vector<CommandEvent> SimBus::drainCommands() {
  std::vector<CommandEvent> out;
  for (auto& [robot, reader] : cmd_readers_)
    for (auto& received : reader->queue().drain())
      if (auto event = convert(received.message, robot)) out.push_back(std::move(*event));
  return out;
}

}  // namespace murmur::world_sim
