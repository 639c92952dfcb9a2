#pragma once

#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "robot_agent/planning/camera_model.h"

namespace murmur::planning {

/// Memo of sequence prefixes for InformationReward::sequence: for the views v_1..v_t, the gain
/// of v_t given v_1..v_{t-1} and the cells v_t crossed. Valid for one grid snapshot only:
/// clear() when the grid changes. Bounded: once full, new prefixes are not stored. Not
/// thread-safe.
class ViewPrefixCache {
 public:
  /// One cached prefix.
  struct Entry {
    std::vector<ViewPose> prefix;
    double gain = 0.0;
    std::vector<std::int32_t> cells;
  };

  /// A cache holding at most `max_entries` prefixes (about 20 kB each at 80 beams of 5 m).
  explicit ViewPrefixCache(std::size_t max_entries = 1024) : max_entries_(max_entries) {}

  /// The entry of exactly this prefix, or nullptr.
  const Entry* find(std::span<const ViewPose> prefix) const;
  /// Stores a prefix's gain and crossed cells; false (nothing stored) when full.
  bool insert(std::span<const ViewPose> prefix, double gain, std::span<const std::int64_t> cells);
  /// Forgets everything (call when the grid changes).
  void clear() {
    map_.clear();
    size_ = 0;
  }
  /// Number of stored prefixes.
  std::size_t size() const { return size_; }

 private:
  static std::uint64_t hashOf(std::span<const ViewPose> prefix);

  std::size_t max_entries_;
  std::size_t size_ = 0;
  std::unordered_map<std::uint64_t, std::vector<Entry>> map_;  // hash -> entries (collisions kept apart)
};

}  // namespace murmur::planning
