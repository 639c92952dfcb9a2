#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <unordered_map>
#include <vector>

#include "common/config/config_issues.h"
#include "robot_agent/sharing/team_delta.h"

namespace murmur::sharing {

/// What waits to be sent to the team. Components are never dropped; support updates are
/// coalesced per component (only the newest absolute value matters), so what waits is bounded
/// by the map's size, not by time. A token bucket releases deltas no faster than the radio
/// carries them, so DDS never holds more than it can send (its KEEP_LAST history would
/// otherwise drop unsent samples). Pure: time is passed in.
class MapOutbox {
 public:
  struct Config {
    double budget_fraction = 0.8;        ///< share of the link's bytes/s for map deltas (views, telemetry use the rest)
    int max_delta_bytes = 16000;         ///< largest delta released at once (also the bucket's burst)
    int overhead_bytes_per_delta = 120;  ///< RTPS/UDP headers and the delta header, estimated

    template <class V>
    void visitFields(V& v) {
      v("budget_fraction", budget_fraction);
      v("max_delta_bytes", max_delta_bytes);
      v("overhead_bytes_per_delta", overhead_bytes_per_delta);
    }
    void validate(config::Issues& issues) const {
      issues.check(budget_fraction > 0.0 && budget_fraction <= 1.0, "budget_fraction", "must be in (0, 1]");
      issues.check(max_delta_bytes >= 256, "max_delta_bytes", "must be >= 256");
      issues.check(overhead_bytes_per_delta >= 0, "overhead_bytes_per_delta", "must be >= 0");
    }
  };

  /// Wire size estimates of idl/map_delta.idl (bytes).
  static constexpr int kComponentBytes = 28;
  static constexpr int kSupportBytes = 8;
  static constexpr int kOriginBytes = 12;
  static constexpr int kBatchHeaderBytes = 8;

  /// `link_bytes_per_s` = 0 means unlimited: everything pending is released at once.
  MapOutbox(Config config, double link_bytes_per_s);

  /// Queues the robot's new components (their support is its own contribution).
  void addComponents(const std::vector<mapping::GaussianComponent>& components);
  /// Queues the robot's absolute contribution to a component's support (replaces an older one).
  void setOwnSupport(mapping::ComponentId id, float own_total);
  /// The next delta to publish at `now_s`, or nothing if nothing waits or the budget is spent.
  std::optional<TeamDelta> next(double now_s);

  std::size_t pendingComponents() const { return components_.size(); }
  std::size_t pendingSupports() const { return support_order_.size(); }
  /// Estimated wire bytes of everything pending.
  std::size_t pendingBytes() const;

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
};

}  // namespace murmur::sharing
