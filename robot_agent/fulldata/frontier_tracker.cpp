#include "robot_agent/fulldata/frontier_tracker.h"

#include <algorithm>
#include <tuple>
#include <unordered_set>

namespace murmur::fulldata {
namespace {

constexpr int kKeyBits = 21;
constexpr int kKeyOffset = 1 << (kKeyBits - 1);
constexpr std::uint64_t kKeyMask = (1ULL << kKeyBits) - 1;

}  // namespace

std::uint64_t FrontierTracker::keyOf(const Eigen::Vector3i& first_cell) {
  const Eigen::Vector3i b = first_cell / GlobalOccupancyGrid::kBlockEdge;  // first cells are multiples of the edge
  const auto part = [](int v) { return static_cast<std::uint64_t>(v + kKeyOffset) & kKeyMask; };
  return part(b.z()) << (2 * kKeyBits) | (part(b.y()) << kKeyBits) | part(b.x());  // z major: keys sort as (z, y, x)
}

Eigen::Vector3i FrontierTracker::firstCellOf(std::uint64_t key) {
  const auto part = [key](int i) { return static_cast<int>((key >> (i * kKeyBits)) & kKeyMask) - kKeyOffset; };
  return Eigen::Vector3i(part(0), part(1), part(2)) * GlobalOccupancyGrid::kBlockEdge;  // x in the low bits
}

FrontierTracker::UpdateStats FrontierTracker::update(const GlobalOccupancyGrid& grid) {
  UpdateStats stats;
  std::unordered_set<std::uint64_t> dirty;
  grid.forEachBlockVersion([&](const Eigen::Vector3i& first, std::uint64_t version) {
    ++stats.blocks;
    const std::uint64_t key = keyOf(first);
    const auto [it, inserted] = versions_.try_emplace(key, version);
    if (!inserted && it->second == version) return;
    it->second = version;
    ++stats.blocks_changed;
    dirty.insert(key);
    // A block's cells are the face neighbours of the boundary cells of the six beside it.
    for (const Eigen::Vector3i& o : GlobalFrontiers::kFaces) dirty.insert(keyOf(first + o * GlobalOccupancyGrid::kBlockEdge));
  });
  std::vector<GlobalFrontiers::Candidate> found;
  for (const std::uint64_t key : dirty) {
    found.clear();
    const Eigen::Vector3i first = firstCellOf(key);
    if (grid.findBlockCells(first) != nullptr) ++stats.blocks_rescanned;
    rules_.blockCandidates(grid, first, found);
    if (found.empty()) candidates_.erase(key);
    else candidates_[key] = found;
  }
  return stats;
}

std::vector<Eigen::Vector3i> FrontierTracker::cells(const GlobalFrontiers::Settled& settled) const {
  std::vector<Eigen::Vector3i> out;
  for (const auto& [key, block] : candidates_)
    for (const GlobalFrontiers::Candidate& c : block)
      if (GlobalFrontiers::isFrontier(c, settled)) out.push_back(c.cell);
  const auto zyx = [](const Eigen::Vector3i& c) { return std::make_tuple(c.z(), c.y(), c.x()); };
  std::sort(out.begin(), out.end(), [&](const Eigen::Vector3i& a, const Eigen::Vector3i& b) { return zyx(a) < zyx(b); });
  return out;
}

std::vector<FrontierCluster> FrontierTracker::clusters(const GlobalFrontiers::Settled& settled) const {
  GlobalFrontiers::Bins bins = rules_.bins();
  for (const auto& [key, block] : candidates_)  // blocks in (z, y, x) order, as the full pass bins
    for (const GlobalFrontiers::Candidate& c : block)
      if (GlobalFrontiers::isFrontier(c, settled)) bins.add(c.cell);
  return bins.clusters();
}

}  // namespace murmur::fulldata
