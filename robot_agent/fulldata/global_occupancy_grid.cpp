#include "robot_agent/fulldata/global_occupancy_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "common/geometry/voxel_traversal.h"

namespace murmur::fulldata {
namespace {

int toFixed(float log_odds) {
  return static_cast<int>(std::lround(log_odds * mapping::OccupancyGrid::kLogOddsScale));
}

constexpr int kShift = 4;  // log2(kBlockEdge)
static_assert((1 << kShift) == GlobalOccupancyGrid::kBlockEdge);
constexpr int kKeyBits = 21;
constexpr int kKeyOffset = 1 << (kKeyBits - 1);

}  // namespace

void GlobalOccupancyGrid::Config::validate(config::Issues& issues) const {
  issues.check(bounds_min_m.allFinite() && bounds_max_m.allFinite(), "bounds_max_m", "must be finite");
  issues.check((bounds_min_m.array() < bounds_max_m.array()).all(), "bounds_max_m", "must exceed bounds_min_m on every axis");
  issues.check((bounds_min_m.array().abs() <= 1.0e5).all() && (bounds_max_m.array().abs() <= 1.0e5).all(), "bounds_max_m",
               "must lie within +-100 km");
}

GlobalOccupancyGrid::GlobalOccupancyGrid(const mapping::OccupancyGrid::Config& cells, const Config& config)
    : cells_(cells),
      hit_q_(toFixed(cells.hit_log_odds)),
      miss_q_(toFixed(cells.miss_log_odds)),
      min_q_(toFixed(cells.min_log_odds)),
      max_q_(toFixed(cells.max_log_odds)) {
  const double res = static_cast<double>(cells.resolution_m);
  for (int i = 0; i < 3; ++i) {
    bounds_.min[i] = static_cast<int>(std::floor(config.bounds_min_m[i] / res));
    bounds_.max[i] = static_cast<int>(std::ceil(config.bounds_max_m[i] / res));
    // Block coordinates must fit the key.
    assert(std::abs(bounds_.min[i] >> kShift) < kKeyOffset && std::abs(bounds_.max[i] >> kShift) < kKeyOffset);
  }
}

std::uint64_t GlobalOccupancyGrid::blockKey(const Eigen::Vector3i& block) {
  const auto part = [](int v) { return static_cast<std::uint64_t>(v + kKeyOffset) & ((1ULL << kKeyBits) - 1); };
  return part(block.x()) | (part(block.y()) << kKeyBits) | (part(block.z()) << (2 * kKeyBits));
}

Eigen::Vector3i GlobalOccupancyGrid::firstCellOfKey(std::uint64_t key) {
  const auto part = [key](int i) {
    return static_cast<int>((key >> (i * kKeyBits)) & ((1ULL << kKeyBits) - 1)) - kKeyOffset;
  };
  return Eigen::Vector3i(part(0), part(1), part(2)) * kBlockEdge;
}

Eigen::Vector3i GlobalOccupancyGrid::blockOf(const Eigen::Vector3i& cell) {
  return Eigen::Vector3i(cell.x() >> kShift, cell.y() >> kShift, cell.z() >> kShift);  // floor (C++20)
}

int GlobalOccupancyGrid::indexInBlock(const Eigen::Vector3i& cell) {
  constexpr int kMask = kBlockEdge - 1;
  return (cell.x() & kMask) + kBlockEdge * ((cell.y() & kMask) + kBlockEdge * (cell.z() & kMask));
}

GlobalOccupancyGrid::Block* GlobalOccupancyGrid::blockFor(const Eigen::Vector3i& cell) {
  std::unique_ptr<Block>& slot = blocks_[blockKey(blockOf(cell))];
  if (!slot) slot = std::make_unique<Block>();
  ++slot->version;
  return slot.get();
}

const GlobalOccupancyGrid::Block* GlobalOccupancyGrid::findBlock(const Eigen::Vector3i& cell) const {
  const auto it = blocks_.find(blockKey(blockOf(cell)));
  return it == blocks_.end() ? nullptr : it->second.get();
}

Eigen::Vector3i GlobalOccupancyGrid::cellOf(const Eigen::Vector3f& p_W) const {
  const float inv = 1.0F / cells_.resolution_m;  // as OccupancyGrid::cellOf, bit for bit
  return Eigen::Vector3i(static_cast<int>(std::floor(p_W.x() * inv)), static_cast<int>(std::floor(p_W.y() * inv)),
                         static_cast<int>(std::floor(p_W.z() * inv)));
}

std::int16_t GlobalOccupancyGrid::rawLogOdds(const Eigen::Vector3i& cell) const {
  const Block* b = findBlock(cell);
  return b == nullptr ? std::int16_t{0} : b->cells[static_cast<std::size_t>(indexInBlock(cell))];
}

bool GlobalOccupancyGrid::integrateBeam(const Eigen::Vector3f& origin_W, const Eigen::Vector3f& end_W, bool in_range) {
  Block* cached = nullptr;
  Eigen::Vector3i cached_block(0, 0, 0);
  const int end_delta = in_range ? hit_q_ : miss_q_;
  const auto visit = [&](const geometry::CellStep<float>& s) {
    const bool at_end = s.ends_here;
    const Eigen::Vector3i cell(s.x, s.y, s.z);
    const Eigen::Vector3i block = blockOf(cell);
    if (cached == nullptr || block != cached_block) {
      cached = blockFor(cell);
      cached_block = block;
    }
    std::int16_t& c = cached->cells[static_cast<std::size_t>(indexInBlock(cell))];
    const int v = c + (at_end ? end_delta : miss_q_);
    c = static_cast<std::int16_t>(std::clamp(v, min_q_, max_q_));
  };
  return geometry::traverseSegment(origin_W, end_W, cells_.resolution_m, bounds_, Eigen::Vector3i(1, 1, 1), visit);
}

void GlobalOccupancyGrid::integrate(const mapping::BeamBatch& beams) {
  assert(beams.in_range.size() == beams.ends_W.size());
  // Pass 1 marks the cells holding the batch's returns; pass 2 walks every beam, misses
  // skipping marked cells (OccupancyGrid::integrate); then the marks are cleared.
  marked_.clear();
  for (std::size_t i = 0; i < beams.ends_W.size(); ++i) {
    if (beams.in_range[i] == 0) continue;
    const Eigen::Vector3i cell = cellOf(beams.ends_W[i]);
    if (!bounds_.contains(cell)) continue;
    Block* b = blockFor(cell);
    const int k = indexInBlock(cell);
    std::uint64_t& word = b->hit_marks[static_cast<std::size_t>(k >> 6)];
    const std::uint64_t bit = 1ULL << (k & 63);
    if ((word & bit) == 0) {
      word |= bit;
      marked_.emplace_back(b, k);
    }
  }
  Block* cached = nullptr;
  Eigen::Vector3i cached_block(0, 0, 0);
  for (std::size_t i = 0; i < beams.ends_W.size(); ++i) {
    const bool in_range = beams.in_range[i] != 0;
    const int end_delta = in_range ? hit_q_ : miss_q_;
    const auto visit = [&](const geometry::CellStep<float>& s) {
      const bool at_end = s.ends_here;
      const Eigen::Vector3i cell(s.x, s.y, s.z);
      const Eigen::Vector3i block = blockOf(cell);
      if (cached == nullptr || block != cached_block) {
        cached = blockFor(cell);
        cached_block = block;
      }
      const int k = indexInBlock(cell);
      const bool hit = at_end && in_range;
      if (!hit && ((cached->hit_marks[static_cast<std::size_t>(k >> 6)] >> (k & 63)) & 1ULL) != 0) return;
      std::int16_t& c = cached->cells[static_cast<std::size_t>(k)];
      const int v = c + (at_end ? end_delta : miss_q_);
      c = static_cast<std::int16_t>(std::clamp(v, min_q_, max_q_));
    };
    geometry::traverseSegment(beams.origin_W, beams.ends_W[i], cells_.resolution_m, bounds_, Eigen::Vector3i(1, 1, 1), visit);
  }
  for (const auto& [b, k] : marked_) b->hit_marks[static_cast<std::size_t>(k >> 6)] &= ~(1ULL << (k & 63));
}

long long GlobalOccupancyGrid::observedCellCount() const {
  long long n = 0;
  for (const auto& [key, block] : blocks_)
    n += std::count_if(block->cells.begin(), block->cells.end(), [](std::int16_t q) { return q != 0; });
  return n;
}

void GlobalOccupancyGrid::copyBox(const geometry::CellBox& box, std::vector<std::int16_t>& out) const {
  out.assign(static_cast<std::size_t>(std::max(0LL, box.volume())), 0);
  if (box.empty()) return;
  std::size_t index = 0;
  Eigen::Vector3i cell;
  for (cell.z() = box.min.z(); cell.z() < box.max.z(); ++cell.z())
    for (cell.y() = box.min.y(); cell.y() < box.max.y(); ++cell.y()) {
      const Block* b = nullptr;
      int block_x = 0;
      for (cell.x() = box.min.x(); cell.x() < box.max.x(); ++cell.x(), ++index) {
        if (b == nullptr || (cell.x() >> kShift) != block_x) {
          b = findBlock(cell);
          block_x = cell.x() >> kShift;
          if (b == nullptr) {
            // Skip to the next block along x.
            const int next = (block_x + 1) << kShift;
            const int skip = std::min(next, box.max.x()) - cell.x() - 1;
            cell.x() += skip;
            index += static_cast<std::size_t>(skip);
            continue;
          }
        }
        out[index] = b->cells[static_cast<std::size_t>(indexInBlock(cell))];
      }
    }
}

}  // namespace murmur::fulldata
