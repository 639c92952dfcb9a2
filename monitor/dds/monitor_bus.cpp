#include "monitor/dds/monitor_bus.h"

#include <cstdlib>
#include <type_traits>

#include "common/dds/topics.h"
#include "monitor/traffic/traffic_meter.h"

namespace murmur::monitor {

namespace {

ParticipantPrefix prefixOf(const std::array<std::uint8_t, 16>& guid) {
  ParticipantPrefix p{};
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = guid[i];
  return p;
}

/// `message` serialised as the DDS writer did (CDR with its encapsulation header).
template <class PubSubType>
std::vector<std::uint8_t> cdrOf(typename PubSubType::type& message) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&message)());
  if (!type.serialize(&message, &payload)) return {};
  return {payload.data, payload.data + payload.length};
}

/// The generated type a TypedReader reads.
template <class Reader>
struct PubSubOf;
template <class PubSubType>
struct PubSubOf<dds::TypedReader<PubSubType>> {
  using type = PubSubType;
};

bool withoutStatistics() {
  // The monitor's own participants must not publish statistics (they would register Fast DDS's
  // statistics types under the names RtpsSentReader uses, and add traffic of their own).
  ::unsetenv("FASTDDS_STATISTICS");
  return true;
}

}  // namespace

std::vector<std::pair<std::string, std::uint32_t>> trafficKindsOf(const TeamSample& sample) {
  std::vector<std::pair<std::string, std::uint32_t>> out{{dds::topicLabel(sample.topic), sample.bytes}};
  if (sample.topic != dds::Topic::kMapDelta) return out;
  if (sample.map.components > 0) out.emplace_back(kComponentsKind, sample.map.components);
  if (sample.map.supports > 0) out.emplace_back(kSupportsKind, sample.map.supports);
  return out;
}

MonitorBus::MonitorBus(const dds::DdsConfig& config, int frames_of_robots, std::size_t frame_queue_depth, bool wire_statistics)
    : statistics_off_(withoutStatistics()),
      sim_(dds::Domain::kSim, config, "monitor_sim"),
      team_(dds::Domain::kTeam, config, "monitor"),
      clock_reader_(sim_, dds::Topic::kClock, 64),
      telemetry_reader_(team_, dds::Topic::kTelemetry, 4096),
      map_reader_(team_, dds::Topic::kMapDelta, 4096),
      view_reader_(team_, dds::Topic::kViewDelta, 4096),
      point_reader_(team_, dds::Topic::kPointDelta, 4096) {
  for (int r = 1; r <= frames_of_robots; ++r)
    frame_readers_[static_cast<std::uint16_t>(r)] =
        std::make_unique<dds::TypedReader<msg::DepthFramePubSubType>>(sim_, dds::Topic::kDepthFrame, frame_queue_depth, r);
  if (wire_statistics) wire_reader_ = std::make_unique<RtpsSentReader>(team_, 4096);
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
  for (auto& received : reader.queue().drain()) {
    out.push_back({topic, received.message.robot(), received.serialized_bytes, prefixOf(received.writer_guid), {}, {}});
    if (keep_cdr_ && keep_cdr_(topic)) out.back().cdr = cdrOf<typename PubSubOf<Reader>::type>(received.message);
    if constexpr (std::is_same_v<Reader, dds::TypedReader<msg::MapDeltaPubSubType>>) {
      out.back().map = mapDeltaBytes(received.message);
      for (MapEllipse& e : ellipsesOf(received.message)) ellipses_.push_back(e);
    } else if constexpr (std::is_same_v<Reader, dds::TypedReader<msg::ViewDeltaPubSubType>>) {
      view_changes_.push_back(viewChangesOf(received.message));
    }
  }
}

std::vector<TeamSample> MonitorBus::drainTeam() {
  std::vector<TeamSample> out;
  for (auto& received : telemetry_reader_.queue().drain()) {
    out.push_back({dds::Topic::kTelemetry, received.message.robot(), received.serialized_bytes, prefixOf(received.writer_guid), {}, {}});
    if (keep_cdr_ && keep_cdr_(dds::Topic::kTelemetry))
      out.back().cdr = cdrOf<msg::TelemetryPubSubType>(received.message);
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

std::vector<MapEllipse> MonitorBus::drainEllipses() {
  std::vector<MapEllipse> out;
  out.swap(ellipses_);
  return out;
}

std::vector<ViewChanges> MonitorBus::drainViewChanges() {
  std::vector<ViewChanges> out;
  out.swap(view_changes_);
  return out;
}

std::vector<WireSample> MonitorBus::drainWire() { return wire_reader_ ? wire_reader_->drain() : std::vector<WireSample>{}; }

int MonitorBus::wireWritersMatched() const { return wire_reader_ ? wire_reader_->matchedWriters() : 0; }

std::uint64_t MonitorBus::framesDropped() const {
  std::uint64_t sum = 0;
  for (const auto& [robot, reader] : frame_readers_) sum += reader->queue().dropped();
  return sum;
}

std::optional<ClockSample> MonitorBus::latestClock() {
  std::optional<ClockSample> latest;
  for (auto& received : clock_reader_.queue().drain())
    latest = ClockSample{received.message.tick(), received.message.stamp_ns(), received.message.final_tick()};
  return latest;
}

}  // namespace murmur::monitor
