#include "robot_agent/fulldata/local_grid_cut.h"

#include <algorithm>
#include <cmath>
#include <deque>

namespace murmur::fulldata {
namespace {

int toFixed(float log_odds) {
  return static_cast<int>(std::lround(log_odds * mapping::OccupancyGrid::kLogOddsScale));
}

constexpr int kMaxUpdates = 63;  // path_bits_ holds one bit per update

}  // namespace

LocalGridCut::LocalGridCut(const mapping::OccupancyGrid::Config& config)
    : grid_(config, Eigen::Vector3f::Zero()), min_q_(toFixed(config.min_log_odds)) {
  const int max_q = toFixed(config.max_log_odds);
  const int hit = toFixed(config.hit_log_odds);
  const int miss = toFixed(config.miss_log_odds);
  const std::size_t n = static_cast<std::size_t>(max_q - min_q_ + 1);
  path_bits_.assign(n, 0);
  path_length_.assign(n, -1);
  // Breadth-first search from unknown (0) over the clamped values: the shortest sequence of
  // single-cell updates reaching each value the grid arithmetic can produce.
  std::deque<int> open;
  path_length_[static_cast<std::size_t>(0 - min_q_)] = 0;
  open.push_back(0);
  while (!open.empty()) {
    const int q = open.front();
    open.pop_front();
    const std::size_t from = static_cast<std::size_t>(q - min_q_);
    if (path_length_[from] >= kMaxUpdates) continue;
    for (const bool is_hit : {true, false}) {
      const int next = std::clamp(q + (is_hit ? hit : miss), min_q_, max_q);
      const std::size_t to = static_cast<std::size_t>(next - min_q_);
      if (path_length_[to] >= 0) continue;
      path_length_[to] = static_cast<std::int8_t>(path_length_[from] + 1);
      path_bits_[to] = path_bits_[from] | (is_hit ? (1ULL << path_length_[from]) : 0ULL);
      open.push_back(next);
    }
  }
}

int LocalGridCut::updatesToReach(int q) const {
  const int i = q - min_q_;
  if (i < 0 || i >= static_cast<int>(path_length_.size())) return -1;
  return path_length_[static_cast<std::size_t>(i)];
}

bool LocalGridCut::setFromUnknown(const Eigen::Vector3i& cell, int q) {
  const int length = updatesToReach(q);
  if (length < 0) return false;
  const std::uint64_t bits = path_bits_[static_cast<std::size_t>(q - min_q_)];
  const Eigen::Vector3f c = grid_.cellCenter(cell);
  const geometry::CellBox only{cell, cell + Eigen::Vector3i::Ones()};
  // A zero-length beam at the cell centre visits only that cell, as its end: a hit when
  // in range, else a miss.
  for (int i = 0; i < length; ++i) grid_.integrateBeam(c, c, ((bits >> i) & 1ULL) != 0, only);
  return true;
}

CutMoveStats LocalGridCut::moveTo(const Eigen::Vector3f& center_W, const GlobalOccupancyGrid& global) {
  CutMoveStats stats;
  const mapping::ExposedSlabs slabs = grid_.moveTo(center_W);
  for (int s = 0; s < slabs.count; ++s) {
    const geometry::CellBox& box = slabs.boxes[static_cast<std::size_t>(s)];
    stats.cells_exposed += box.volume();
    global.copyBox(box, scratch_);
    std::size_t index = 0;
    Eigen::Vector3i cell;
    for (cell.z() = box.min.z(); cell.z() < box.max.z(); ++cell.z())
      for (cell.y() = box.min.y(); cell.y() < box.max.y(); ++cell.y())
        for (cell.x() = box.min.x(); cell.x() < box.max.x(); ++cell.x(), ++index) {
          const int q = scratch_[index];
          if (q == 0) continue;
          if (setFromUnknown(cell, q)) ++stats.cells_refilled;
          else ++stats.unreachable;
        }
  }
  return stats;
}

}  // namespace murmur::fulldata
