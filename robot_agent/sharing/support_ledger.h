#pragma once

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "robot_agent/mapping/gaussian_component.h"
#include "robot_agent/sharing/store_digest.h"

namespace murmur::sharing {

/// Supports as a grow-only counter per component (ARCHITECTURE section 2): one absolute value
/// per (component, contributing robot), merged by max, summed in robot order. Duplicated,
/// reordered or retransmitted updates converge to the same total, bit for bit, on every
/// robot. Keeps, per contributor, an order-independent digest of its contributions (for the
/// catch-up exchange, docs/sharing.md). Pure; not thread-safe.
class SupportLedger {
 public:
  /// Raises `robot`'s contribution to `id` to `value` if it is larger; returns true if the
  /// total changed.
  bool setContribution(mapping::ComponentId id, std::uint16_t robot, float value);
  /// Adds `delta` (> 0) to `robot`'s contribution (the local robot's own matches).
  void addContribution(mapping::ComponentId id, std::uint16_t robot, float delta);
  /// Sum of contributions, in ascending robot order (0 if unknown).
  float total(mapping::ComponentId id) const;
  /// `robot`'s contribution (0 if none).
  float contribution(mapping::ComponentId id, std::uint16_t robot) const;
  /// Number of components with at least one contribution.
  std::size_t size() const { return contributions_.size(); }
  /// Heap bytes held, estimated.
  std::size_t memoryBytes() const;
  /// Digest of every contribution `robot` made (empty digest if none).
  StoreDigest digestOf(std::uint16_t robot) const;
  /// Calls `f(id, robot, value)` for every contribution, in no particular order.
  template <class F>
  void forEach(F&& f) const {
    for (const auto& [id, list] : contributions_)
      for (const auto& [robot, value] : list) f(id, robot, value);
  }

 private:
  /// (robot, value) pairs sorted by robot: teams are small, a flat vector beats a map.
  using Contributions = std::vector<std::pair<std::uint16_t, float>>;
  void changed(mapping::ComponentId id, std::uint16_t robot, float old_value, float new_value);

  std::unordered_map<mapping::ComponentId, Contributions> contributions_;
  std::unordered_map<std::uint16_t, StoreDigest> digests_;  ///< per contributor, kept incrementally
};

}  // namespace murmur::sharing
