#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <unordered_map>
#include <vector>

#include "common/config/config_issues.h"
#include "common/wire/map_wire.h"
#include "robot_agent/sharing/team_delta.h"

namespace murmur::sharing {

/// What waits to be sent to the team. Components are never dropped; support updates are
/// coalesced per component (only the newest absolute value matters), so what waits is bounded
/// by the map's size, not by time. A token bucket releases deltas no faster than the radio
/// carries them, so DDS never holds more than it can send (its KEEP_LAST history would
/// otherwise drop unsent samples). A second lane carries bulk resends (catch-up of a late or
/// restarted teammate, returns to a restarted owner) in ready-made chunks; when both lanes
/// wait they take turns, so a catch-up neither starves fresh data nor is starved by it.
/// A support update that changed less than `support_min_relative_change` since the value last
/// sent is held back (supports are absolute, so intermediate values may be skipped) and sent
/// at its newest value by the next periodic flush: every held value reaches the team within
/// `support_flush_period_s`, so digests still converge exactly. Fresh data is batched over
/// `batch_frames` frames (each RTPS sample costs about 150 B of headers per reader on the wire):
/// components accumulate and support updates coalesce, and the batch goes out early when it
/// fills a delta or no frame came for `batch_idle_s` (quiescence, the end of a run). Pure:
/// time is passed in.
class MapOutbox {
 public:
  struct Config {
    double budget_fraction = 0.8;        ///< share of the link's bytes/s for map deltas (views, telemetry use the rest)
    int max_delta_bytes = 16000;         ///< largest delta released at once (also the bucket's burst)
    int overhead_bytes_per_delta = 120;  ///< RTPS/UDP headers and the delta header, estimated
    int bulk_chunk_bytes = 4000;         ///< largest bulk (catch-up) delta
    /// A sent support's update waits until it differs by this share of the value last sent (0 = send every change).
    double support_min_relative_change = 0.25;
    /// Wall seconds between flushes of the held support updates (each sent at its exact newest value).
    double support_flush_period_s = 2.0;
    /// Frames whose fresh components and support updates go out in one delta (1 = a delta per frame).
    int batch_frames = 10;
    /// Wall seconds without a new frame after which a partial batch goes out (quiescence, end of run).
    double batch_idle_s = 1.0;

    template <class V>
    void visitFields(V& v) {
      v("budget_fraction", budget_fraction);
      v("max_delta_bytes", max_delta_bytes);
      v("overhead_bytes_per_delta", overhead_bytes_per_delta);
      v("bulk_chunk_bytes", bulk_chunk_bytes);
      v("support_min_relative_change", support_min_relative_change);
      v("support_flush_period_s", support_flush_period_s);
      v("batch_frames", batch_frames);
      v("batch_idle_s", batch_idle_s);
    }
    void validate(config::Issues& issues) const {
      issues.check(budget_fraction > 0.0 && budget_fraction <= 1.0, "budget_fraction", "must be in (0, 1]");
      issues.check(max_delta_bytes >= 256, "max_delta_bytes", "must be >= 256");
      issues.check(overhead_bytes_per_delta >= 0, "overhead_bytes_per_delta", "must be >= 0");
      issues.check(bulk_chunk_bytes >= 256 && bulk_chunk_bytes <= max_delta_bytes, "bulk_chunk_bytes",
                   "must be in [256, max_delta_bytes]");
      issues.check(support_min_relative_change >= 0.0 && support_min_relative_change <= 10.0,
                   "support_min_relative_change", "must be in [0, 10]");
      issues.check(support_flush_period_s > 0.0, "support_flush_period_s", "must be > 0");
      // One origin per frame: at most 255 frames keep a batch within MapDelta's 255 origins.
      issues.check(batch_frames >= 1 && batch_frames <= 255, "batch_frames", "must be in [1, 255]");
      issues.check(batch_idle_s > 0.0 && batch_idle_s <= 60.0, "batch_idle_s", "must be in (0, 60]");
    }
  };

  /// Estimated wire bytes handed out so far, by kind (the sender's split of the map traffic).
  struct SentBytes {
    std::uint64_t deltas = 0;             ///< deltas released (fresh and bulk)
    std::uint64_t overhead_bytes = 0;     ///< per-delta headers (overhead_bytes_per_delta each)
    std::uint64_t component_bytes = 0;    ///< fresh components, their sensor origins included
    std::uint64_t support_bytes = 0;      ///< fresh support updates, their batch headers included
    std::uint64_t bulk_bytes = 0;         ///< catch-up re-sends and returns (components and supports)
    std::uint64_t supports = 0;           ///< fresh support updates sent
    std::uint64_t supports_held = 0;      ///< support updates held back below the threshold (later superseded or flushed)
  };

  /// `link_bytes_per_s` = 0 means unlimited: everything pending is released at once.
  MapOutbox(Config config, double link_bytes_per_s);

  /// Queues the robot's new components of one frame (their support is its own contribution);
  /// call once per mapped frame, also with none: frames count towards `batch_frames`.
  void addComponents(const std::vector<mapping::GaussianComponent>& components);
  /// Queues the robot's absolute contribution to a component's support (replaces an older one).
  void setOwnSupport(mapping::ComponentId id, float own_total);
  /// Queues a bulk resend under `tag` (callers use it to keep one resend per purpose):
  /// `components` (any owners; their `support` must be `contributor`'s contribution) go out
  /// grouped by owner incarnation, then `contributions` of `contributor` (0 = the sender).
  /// Replaces what still waits under the same tag, so the lane stays bounded by the map.
  void addBulk(std::uint32_t tag, const std::vector<mapping::GaussianComponent>& components,
               const std::vector<SupportChange>& contributions, std::uint16_t contributor);
  /// The next delta to publish at `now_s`, or nothing if nothing waits or the budget is spent.
  std::optional<TeamDelta> next(double now_s);

  std::size_t pendingComponents() const { return components_.size(); }
  std::size_t pendingSupports() const { return support_order_.size(); }
  /// Frames queued since the last fresh batch started going out.
  int framesInBatch() const { return frames_in_batch_; }
  /// Support updates held back below the relative threshold (sent by the next flush).
  std::size_t heldSupports() const { return held_.size(); }
  /// Bulk chunks waiting (all tags).
  std::size_t pendingBulk() const { return bulk_.size(); }
  /// True when nothing at all waits.
  bool empty() const { return components_.empty() && support_order_.empty() && held_.empty() && bulk_.empty(); }
  /// Estimated wire bytes of everything pending.
  std::size_t pendingBytes() const;
  /// What was handed out so far, by kind.
  const SentBytes& sent() const { return sent_; }

 private:
  Config config_;
  double rate_bytes_per_s_;
  double tokens_;
  double last_s_ = -1.0;
  std::deque<mapping::GaussianComponent> components_;
  std::unordered_map<mapping::ComponentId, std::size_t> component_index_;  ///< id -> position offset
  std::size_t popped_components_ = 0;
  std::unordered_map<mapping::ComponentId, float> supports_;
  std::deque<mapping::ComponentId> support_order_;
  std::unordered_map<mapping::ComponentId, float> last_sent_;  ///< support last sent per component (fresh lane)
  std::unordered_map<mapping::ComponentId, float> held_;       ///< updates below the threshold, newest value
  std::deque<mapping::ComponentId> held_order_;                ///< flush order (ids no longer held are skipped)
  double last_flush_s_ = -1.0;
  SentBytes sent_;
  struct Chunk {
    std::uint32_t tag;
    int bytes;
    TeamDelta delta;
  };
  std::optional<TeamDelta> nextFresh(double budget, bool unlimited, double& bytes);
  /// True when fresh data waits and its batch may go out at `now_s`.
  bool freshDue(double now_s) const;
  int frames_in_batch_ = 0;     ///< frames added since the current batch started
  bool frame_unseen_ = false;   ///< a frame was added since the last next()
  double last_frame_s_ = -1.0;  ///< wall time at which next() first saw the newest frame
  bool releasing_ = false;      ///< a batch is going out (under a cap it may take several deltas)
  /// Queues every held support update (at its newest value) for sending.
  void flushHeld();
  std::deque<Chunk> bulk_;
  std::size_t bulk_bytes_ = 0;
  bool bulk_turn_ = false;  ///< when both lanes wait, whose turn it is
};

}  // namespace murmur::sharing
