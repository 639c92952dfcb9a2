#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "robot_agent/mapping/gaussian_component.h"
#include "robot_agent/sharing/store_digest.h"

namespace murmur::sharing {

/// Supports as a grow-only counter per component (docs/sharing.md): one absolute value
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
      for (const Entry& e : list) f(id, e.first, e.second);
  }

 private:
  using Entry = std::pair<std::uint16_t, float>;
  /// (robot, value) pairs sorted by robot. Most components have one to three contributors:
  /// those live inline (no allocation per component, which dominated ingest), more spill
  /// to the heap.
  class Contributions {
   public:
    const Entry* begin() const { return heap_.empty() ? inline_.data() : heap_.data(); }
    const Entry* end() const { return begin() + size(); }
    std::size_t size() const { return heap_.empty() ? n_ : heap_.size(); }
    std::size_t heapBytes() const { return heap_.capacity() * sizeof(Entry); }
    /// The entry of `robot`, inserted with value 0 if missing (`inserted` says so).
    Entry& slot(std::uint16_t robot, bool& inserted);

   private:
    std::array<Entry, 3> inline_{};
    std::uint8_t n_ = 0;
    std::vector<Entry> heap_;
  };
  void changed(mapping::ComponentId id, std::uint16_t robot, float old_value, float new_value);
  StoreDigest& digestSlot(std::uint16_t robot);

  std::unordered_map<mapping::ComponentId, Contributions> contributions_;
  std::vector<std::pair<std::uint16_t, StoreDigest>> digests_;  ///< per contributor, kept incrementally
};

}  // namespace murmur::sharing
