#include "robot_agent/planning/view_prefix_cache.h"

#include <bit>
#include <cassert>
#include <limits>

#include "common/geometry/splitmix64.h"

namespace murmur::planning {
namespace {

std::uint64_t mix(std::uint64_t h, double v) { return geometry::hashCombine(h, std::bit_cast<std::uint64_t>(v)); }

bool samePrefix(std::span<const ViewPose> a, const std::vector<ViewPose>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].position_W != b[i].position_W || a[i].yaw_rad != b[i].yaw_rad) return false;
  return true;
}

}  // namespace

std::uint64_t ViewPrefixCache::hashOf(std::span<const ViewPose> prefix) {
  std::uint64_t h = prefix.size();
  for (const ViewPose& p : prefix) {
    h = mix(h, p.position_W.x());
    h = mix(h, p.position_W.y());
    h = mix(h, p.position_W.z());
    h = mix(h, p.yaw_rad);
  }
  return h;
}

const ViewPrefixCache::Entry* ViewPrefixCache::find(std::span<const ViewPose> prefix) const {
  const auto it = map_.find(hashOf(prefix));
  if (it == map_.end()) return nullptr;
  for (const Entry& e : it->second)
    if (samePrefix(prefix, e.prefix)) return &e;
  return nullptr;
}

bool ViewPrefixCache::insert(std::span<const ViewPose> prefix, double gain, std::span<const std::int64_t> cells) {
  if (size_ >= max_entries_) return false;
  Entry e;
  e.prefix.assign(prefix.begin(), prefix.end());
  e.gain = gain;
  e.cells.reserve(cells.size());
  for (std::int64_t c : cells) {
    assert(c >= 0 && c <= std::numeric_limits<std::int32_t>::max());
    e.cells.push_back(static_cast<std::int32_t>(c));
  }
  map_[hashOf(prefix)].push_back(std::move(e));
  ++size_;
  return true;
}

}  // namespace murmur::planning
