#include "robot_agent/planning/grid_snapshot_builder.h"

#include <cassert>
#include <cmath>

namespace murmur::planning {
namespace {

// Same arithmetic as OccupancyGrid::probability (float log-odds, float exp), so equal bit for bit.
float probabilityOfFixed(int q) {
  const float log_odds = static_cast<float>(q) / mapping::OccupancyGrid::kLogOddsScale;
  return 1.0F / (1.0F + std::exp(-log_odds));
}

int toFixed(float log_odds) { return static_cast<int>(std::lround(log_odds * mapping::OccupancyGrid::kLogOddsScale)); }

}  // namespace

ClampThresholds clampThresholds(const mapping::OccupancyGrid::Config& config) {
  constexpr double kMargin = 1e-4;
  return {static_cast<double>(probabilityOfFixed(toFixed(config.min_log_odds))) + kMargin,
          static_cast<double>(probabilityOfFixed(toFixed(config.max_log_odds))) - kMargin};
}

GridSnapshotBuilder::GridSnapshotBuilder(const mapping::OccupancyGrid::Config& config)
    : min_q_(toFixed(config.min_log_odds)), resolution_m_(config.resolution_m) {
  const int max_q = toFixed(config.max_log_odds);
  assert(max_q >= min_q_);
  probability_.resize(static_cast<std::size_t>(max_q - min_q_ + 1));
  for (int q = min_q_; q <= max_q; ++q) probability_[static_cast<std::size_t>(q - min_q_)] = probabilityOfFixed(q);
}

float GridSnapshotBuilder::probabilityOfRaw(int q) const {
  const int i = q - min_q_;
  if (i < 0 || i >= static_cast<int>(probability_.size())) return probabilityOfFixed(q);
  return probability_[static_cast<std::size_t>(i)];
}

void GridSnapshotBuilder::fill(const mapping::OccupancyGrid& grid, GridSnapshot& out) const {
  assert(grid.config().resolution_m == resolution_m_);
  const geometry::CellBox& box = grid.box();
  out.resolution_m = resolution_m_;
  out.origin_W = box.min.cast<double>() * static_cast<double>(resolution_m_);
  out.dims = box.max - box.min;
  out.occupancy.resize(static_cast<std::size_t>(out.size()));
  // One pass in the snapshot's order (x fastest). OccupancyGrid exposes no storage rows, so
  // each cell goes through the (non-virtual, bounds-checked) rawLogOdds accessor; the
  // probability comes from the table.
  const float* table = probability_.data();
  const int table_size = static_cast<int>(probability_.size());
  std::size_t out_index = 0;
  Eigen::Vector3i cell;
  for (cell.z() = box.min.z(); cell.z() < box.max.z(); ++cell.z()) {
    for (cell.y() = box.min.y(); cell.y() < box.max.y(); ++cell.y()) {
      for (cell.x() = box.min.x(); cell.x() < box.max.x(); ++cell.x()) {
        const int i = grid.rawLogOdds(cell) - min_q_;
        out.occupancy[out_index++] = (i >= 0 && i < table_size) ? table[i] : probabilityOfRaw(i + min_q_);
      }
    }
  }
}

GridSnapshot GridSnapshotBuilder::build(const mapping::OccupancyGrid& grid) const {
  GridSnapshot out;
  fill(grid, out);
  return out;
}

}  // namespace murmur::planning
