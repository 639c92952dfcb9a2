#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/sensor/depth_image.h"
#include "robot_agent/mapping/pipeline/frame_mapper.h"
#include "robot_agent/sharing/map_outbox.h"
#include "robot_agent/sharing/store_checkpoint.h"
#include "robot_agent/sharing/store_digest.h"
#include "robot_agent/sharing/team_map.h"
#include "robot_agent/sharing/team_map_merger.h"
#include "robot_agent/sharing/team_sync.h"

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
  std::uint64_t undecodable = 0;         ///< of those, refused by the codec
  std::uint64_t recovered_components = 0;  ///< components restored from a checkpoint
  std::uint64_t returned_components = 0;   ///< own components of older incarnations returned by teammates
  std::uint64_t resends = 0;             ///< own-map re-sends queued (catch-up)
  std::uint64_t returns = 0;             ///< returns queued to restarted teammates
  std::uint64_t components_sent = 0;     ///< fresh components handed to the bus
  std::uint64_t supports_sent = 0;       ///< fresh support updates handed to the bus
  std::uint64_t resent_components = 0;   ///< components in re-sends and returns
  std::uint64_t resent_supports = 0;     ///< support values in re-sends and returns
  double last_mapping_ms = 0.0;
  mapping::FrameTimings last_timings;   ///< per-step durations of the last frame
};

/// Rejects of one sender, per reason (index: sharing::RejectReason).
using RejectCounts = std::array<std::uint32_t, static_cast<int>(sharing::RejectReason::kCount)>;

/// One robot's map, the adapter between its frames and deltas and the cores: a frame goes
/// through the pipeline (mapping::FrameMapper, which owns the local grid) and its evidence into
/// the team map (sharing::TeamMap, which owns the store, the ledger and the digests); teammates'
/// deltas go into the team map and what they add comes back to the grid; what to send waits in
/// the outbox; the catch-up exchange is sharing::TeamSync. No DDS: deltas in and out are plain
/// values; the bus encodes them.
class MappingNode {
 public:
  MappingNode(const mapping::FrameMapper::Config& mapping, const sharing::TeamMapMerger::Config& merge,
              const sharing::MapOutbox::Config& outbox, const sharing::TeamSync::Config& sync, double link_bytes_per_s,
              std::uint16_t robot, std::uint16_t incarnation, int team_size, mapping::FrameMapper::TimeSource now_s);

  /// Maps one depth image; queues its new components and raised supports for the team.
  mapping::FrameStats onFrame(const sensor::DepthImage& image, const Eigen::Vector3d& robot_position_W,
                              std::uint64_t stamp_ns);
  /// Merges a teammate's delta (`undecodable` records already dropped by the codec).
  sharing::MergeResult onRemote(const sharing::TeamDelta& delta, std::uint32_t undecodable, double now_s);
  /// A teammate's telemetry report (catch-up decisions).
  void onPeerReport(const sharing::PeerReport& report, double now_s);
  /// Queues the catch-up re-sends and returns that are due at `now_s`.
  void syncTeam(double now_s);
  /// The next delta to publish at wall time `now_s` (token bucket of the link), or nothing.
  std::optional<sharing::TeamDelta> nextOutgoing(double now_s);

  /// What to write to the checkpoint file.
  sharing::Checkpoint checkpoint() const;
  /// Restores a checkpoint of this robot (any older incarnation) and queues its own
  /// components for re-announcement; false (nothing changed) if it is another robot's.
  bool restore(const sharing::Checkpoint& checkpoint);

  const mapping::FrameMapper& mapper() const { return mapper_; }
  const mapping::GmmStore& store() const { return team_.store(); }
  const MappingTotals& totals() const { return totals_; }
  const sharing::MapOutbox& outbox() const { return outbox_; }
  /// Order-independent digest of the store (count, value), kept incrementally.
  std::pair<std::uint64_t, std::uint64_t> digest() const { return team_.digest(); }
  /// Components created by this robot (all incarnations) in the store.
  std::size_t ownComponents() const { return ownerView(robot_).components.count(); }
  /// This robot's view of one owner's data (as reported in telemetry).
  sharing::OwnerView ownerView(std::uint16_t owner) const;
  /// Views of every owner it holds data of, itself included, ascending robot.
  std::vector<sharing::OwnerView> ownerViews() const;
  /// Rejects per sender and reason, cumulative.
  const std::map<std::uint16_t, RejectCounts>& rejectsBySender() const { return rejects_; }
  /// The same digest recomputed by a full scan (tests).
  std::pair<std::uint64_t, std::uint64_t> scanDigest() const { return team_.scanDigest(); }

 private:
  std::uint16_t robot_;
  std::uint16_t incarnation_;
  mapping::FrameMapper mapper_;
  sharing::TeamMap team_;
  sharing::MapOutbox outbox_;
  sharing::TeamSync sync_;
  MappingTotals totals_;
  std::uint32_t seq_ = 0;
  std::uint64_t last_stamp_ns_ = 0;
  std::map<std::uint16_t, std::pair<std::uint16_t, std::uint32_t>> heard_;  ///< sender -> (incarnation, last seq)
  std::map<std::uint16_t, RejectCounts> rejects_;
};

}  // namespace murmur::robot_agent
