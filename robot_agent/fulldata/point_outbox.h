#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

#include "common/config/config_issues.h"
#include "robot_agent/fulldata/point_batch.h"

namespace murmur::fulldata {

/// Outgoing point batches, released by a token bucket at a share of the link's bytes per
/// second (as sharing::MapOutbox releases map deltas), so that the DDS history never holds
/// more than the link carries. Oldest first; beyond `max_queued` the oldest are dropped and
/// counted. Pure: times passed in.
class PointOutbox {
 public:
  /// Link share and queue bound.
  struct Config {
    double link_share = 0.8;      ///< fraction of the link's bytes/s the batches may use
    double burst_s = 0.5;         ///< bucket depth in seconds of that rate
    int max_queued = 4096;        ///< batches kept before the oldest are dropped

    /// Lists every field with its YAML key.
    template <class V>
    void visitFields(V& v) {
      v("link_share", link_share);
      v("burst_s", burst_s);
      v("max_queued", max_queued);
    }
    /// Reports out-of-range values.
    void validate(config::Issues& issues) const {
      issues.check(link_share > 0.0 && link_share <= 1.0, "link_share", "must be in (0, 1]");
      issues.check(burst_s > 0.0, "burst_s", "must be > 0");
      issues.check(max_queued >= 1, "max_queued", "must be >= 1");
    }
  };

  /// `link_bytes_per_s` <= 0: unlimited (every batch is released at once).
  PointOutbox(const Config& config, double link_bytes_per_s);

  /// Queues a batch.
  void push(PointBatch batch);
  /// The next batch the bucket allows at `now_s` (seconds, any monotonic epoch), or nothing.
  std::optional<PointBatch> next(double now_s);
  /// True when nothing waits.
  bool empty() const { return queue_.empty(); }
  /// Payload bytes waiting.
  std::size_t pendingBytes() const { return pending_bytes_; }
  /// Batches dropped from a full queue.
  std::uint64_t dropped() const { return dropped_; }

 private:
  Config config_;
  double rate_bytes_per_s_;
  double tokens_ = 0.0;
  double last_s_ = -1.0;
  std::deque<PointBatch> queue_;
  std::size_t pending_bytes_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace murmur::fulldata
