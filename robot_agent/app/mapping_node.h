#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "robot_agent/mapping/frame/depth_frame_view.h"
#include "robot_agent/mapping/pipeline/frame_mapper.h"
#include "robot_agent/sharing/map_outbox.h"
#include "robot_agent/sharing/team_map_merger.h"

namespace murmur::robot_agent {

/// Cumulative mapping and sharing counters, for telemetry.
struct MappingTotals {
  std::uint64_t frames = 0;
  std::uint64_t bad_frames = 0;
  std::uint64_t points_in = 0;
  std::uint64_t points_novel = 0;
  std::uint64_t points_matched = 0;
  std::uint64_t components_created = 0;
  std::uint64_t novel_points_bytes = 0;  ///< counterfactual: sharing novel points instead
  std::uint64_t raw_depth_bytes = 0;     ///< counterfactual: sharing raw depth
  std::uint64_t remote_components = 0;   ///< teammates' components merged
  std::uint64_t rejected = 0;            ///< teammates' records refused (all reasons)
  double last_mapping_ms = 0.0;
  mapping::FrameTimings last_timings;   ///< per-step durations of the last frame
};

/// One robot's map: runs the per-frame pipeline, keeps supports as the team's grow-only
/// ledger, merges teammates' deltas and queues what to send (no DDS: deltas in and out are
/// plain values; the bus encodes them).
class MappingNode {
 public:
  MappingNode(const mapping::FrameMapper::Config& mapping, const sharing::TeamMapMerger::Config& merge,
              const sharing::MapOutbox::Config& outbox, double link_bytes_per_s, std::uint16_t robot,
              std::uint16_t incarnation, int team_size, mapping::FrameMapper::TimeSource now_s);

  /// Maps one frame; queues its new components and raised supports for the team.
  mapping::FrameStats onFrame(const mapping::DepthFrameView& frame, const Eigen::Isometry3d& T_W_C,
                              const Eigen::Vector3d& robot_position_W, std::uint64_t stamp_ns);
  /// Merges a teammate's delta (`undecodable` records already dropped by the codec).
  sharing::MergeResult onRemote(const sharing::TeamDelta& delta, std::uint32_t undecodable);
  /// The next delta to publish at wall time `now_s` (token bucket of the link), or nothing.
  std::optional<sharing::TeamDelta> nextOutgoing(double now_s);

  const mapping::FrameMapper& mapper() const { return mapper_; }
  const MappingTotals& totals() const { return totals_; }
  const sharing::MapOutbox& outbox() const { return outbox_; }
  /// Order-independent digest of the store (count, value), computed now.
  std::pair<std::uint64_t, std::uint64_t> digest() const;
  /// Components created by this robot (all incarnations) in the store.
  std::size_t ownComponents() const;

 private:
  void keepTotal(mapping::ComponentId id, float total);

  std::uint16_t robot_;
  std::uint16_t incarnation_;
  mapping::FrameMapper mapper_;
  sharing::TeamMapMerger merger_;
  sharing::MapOutbox outbox_;
  MappingTotals totals_;
  std::uint32_t seq_ = 0;
  std::uint64_t last_stamp_ns_ = 0;
};

}  // namespace murmur::robot_agent
