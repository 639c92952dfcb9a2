#pragma once

#include <functional>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <map>
#include <memory>

#include <Eigen/Geometry>

#include "common/dds/dds_node.h"
#include "common/dds/depth_frame_conversion.h"
#include "common/dds/typed_reader.h"
#include "monitor/dds/rtps_sent_reader.h"
#include "monitor/dds/team_decoding.h"

#include "idl/clockPubSubTypes.h"
#include "idl/depth_framePubSubTypes.h"
#include "idl/map_deltaPubSubTypes.h"
#include "idl/point_deltaPubSubTypes.h"
#include "idl/telemetryPubSubTypes.h"
#include "idl/view_deltaPubSubTypes.h"

namespace murmur::monitor {

/// One sample overheard on the TEAM domain.
struct TeamSample {
  dds::Topic topic;
  int robot;
  std::uint32_t bytes;  ///< CDR payload size
  ParticipantPrefix participant{};  ///< the writer's participant (attributes wire statistics to robots)
  MapDeltaBytes map{};  ///< a MapDelta's components / supports split (zeros for other topics)
  /// The sample serialised again (CDR with its encapsulation header), when the bus was asked to
  /// keep samples (keepCdr); empty otherwise.
  std::vector<std::uint8_t> cdr;
};

/// The traffic kinds one overheard sample counts for, with its bytes in each: its topic label
/// with the whole sample and, for a MapDelta, also "components" and "supports" with their
/// parts, each only when its part is not empty (docs/monitor.md).
std::vector<std::pair<std::string, std::uint32_t>> trafficKindsOf(const TeamSample& sample);

/// The latest tick seen on the SIM domain.
struct ClockSample {
  std::uint32_t tick;
  std::uint64_t stamp_ns;
  bool final_tick;
};

/// A robot's depth frame with its true camera pose (for the evaluation grid).
using FrameSample = dds::SensorFrame;

/// The monitor's passive endpoints: readers only, never a writer of map data.
class MonitorBus {
 public:
  /// Creates both participants and the readers. Throws dds::DdsError.
  /// `frames_of_robots` > 0 also subscribes to robots 1..n's depth frames on SIM, each with a
  /// queue of `frame_queue_depth` frames (the oldest is dropped and counted when it is full).
  /// `wire_statistics` also reads Fast DDS's RTPS_SENT statistics topic on TEAM.
  MonitorBus(const dds::DdsConfig& config, int frames_of_robots, std::size_t frame_queue_depth = 16, bool wire_statistics = true);

  /// Everything received on TEAM since the last call.
  std::vector<TeamSample> drainTeam();
  /// From now on drainTeam() also gives each sample of a topic `keep` accepts as CDR (for the
  /// recording).
  void keepCdr(std::function<bool(dds::Topic)> keep) { keep_cdr_ = std::move(keep); }
  /// Telemetry samples received since the last call (also counted in drainTeam()).
  std::vector<msg::Telemetry> drainTelemetry();
  /// Depth frames received since the last call.
  std::vector<FrameSample> drainFrames();
  /// The newest clock tick received since the last call, if any.
  std::optional<ClockSample> latestClock();
  /// Components of the MapDeltas drained by drainTeam() since the last call.
  std::vector<MapEllipse> drainEllipses();
  /// View changes of the ViewDeltas drained by drainTeam() since the last call.
  std::vector<ViewChanges> drainViewChanges();
  /// RTPS_SENT statistics reports since the last call (empty when statistics are off).
  std::vector<WireSample> drainWire();
  /// Statistics writers matched on TEAM (0: no robot has statistics enabled, or they are off).
  int wireWritersMatched() const;
  /// Depth frames dropped from full queues so far.
  std::uint64_t framesDropped() const;

 private:
  template <class Reader>
  void drainCounts(Reader& reader, dds::Topic topic, std::vector<TeamSample>& out);

  std::function<bool(dds::Topic)> keep_cdr_;
  bool statistics_off_;  ///< set first: FASTDDS_STATISTICS is cleared before the participants exist
  dds::DdsNode sim_;
  dds::DdsNode team_;
  dds::TypedReader<msg::ClockPubSubType> clock_reader_;
  dds::TypedReader<msg::TelemetryPubSubType> telemetry_reader_;
  dds::TypedReader<msg::MapDeltaPubSubType> map_reader_;
  dds::TypedReader<msg::ViewDeltaPubSubType> view_reader_;
  dds::TypedReader<msg::PointDeltaPubSubType> point_reader_;
  std::vector<msg::Telemetry> telemetry_;
  std::vector<MapEllipse> ellipses_;
  std::vector<ViewChanges> view_changes_;
  std::unique_ptr<RtpsSentReader> wire_reader_;
  std::map<std::uint16_t, std::unique_ptr<dds::TypedReader<msg::DepthFramePubSubType>>> frame_readers_;
};

}  // namespace murmur::monitor
