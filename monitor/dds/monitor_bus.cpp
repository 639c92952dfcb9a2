#include "monitor/dds/monitor_bus.h"


namespace murmur::monitor {

MonitorBus::MonitorBus(const dds::DdsConfig& config, int frames_of_robots)
    : sim_(dds::Domain::kSim, config, "monitor_sim"),
      team_(dds::Domain::kTeam, config, "monitor"),
      clock_reader_(sim_, dds::Topic::kClock, 64),
      telemetry_reader_(team_, dds::Topic::kTelemetry, 4096),
      map_reader_(team_, dds::Topic::kMapDelta, 4096),
      view_reader_(team_, dds::Topic::kViewDelta, 4096),
      point_reader_(team_, dds::Topic::kPointDelta, 4096) {
  for (int r = 1; r <= frames_of_robots; ++r)
    frame_readers_[static_cast<std::uint16_t>(r)] =
        std::make_unique<dds::TypedReader<msg::DepthFramePubSubType>>(sim_, dds::Topic::kDepthFrame, 16, r);
}

std::vector<FrameSample> MonitorBus::drainFrames() {
  std::vector<FrameSample> out;
  for (auto& [robot, reader] : frame_readers_) {
    for (auto& received : reader->queue().drain()) {
      std::optional<FrameSample> f = dds::toSensorFrame(std::move(received.message));
      if (!f || f->robot != robot) continue;  // malformed pose, or a frame on another robot's topic
      out.push_back(std::move(*f));
    }
  }
  return out;
}

template <class Reader>
void MonitorBus::drainCounts(Reader& reader, dds::Topic topic, std::vector<TeamSample>& out) {
  for (auto& received : reader.queue().drain()) out.push_back({topic, received.message.robot(), received.serialized_bytes});
}

std::vector<TeamSample> MonitorBus::drainTeam() {
  std::vector<TeamSample> out;
  for (auto& received : telemetry_reader_.queue().drain()) {
    out.push_back({dds::Topic::kTelemetry, received.message.robot(), received.serialized_bytes});
    telemetry_.push_back(std::move(received.message));
  }
  drainCounts(map_reader_, dds::Topic::kMapDelta, out);
  drainCounts(view_reader_, dds::Topic::kViewDelta, out);
  drainCounts(point_reader_, dds::Topic::kPointDelta, out);
  return out;
}

std::vector<msg::Telemetry> MonitorBus::drainTelemetry() {
  std::vector<msg::Telemetry> out;
  out.swap(telemetry_);
  return out;
}

std::optional<ClockSample> MonitorBus::latestClock() {
  std::optional<ClockSample> latest;
  for (auto& received : clock_reader_.queue().drain())
    latest = ClockSample{received.message.tick(), received.message.stamp_ns(), received.message.final_tick()};
  return latest;
}

}  // namespace murmur::monitor
