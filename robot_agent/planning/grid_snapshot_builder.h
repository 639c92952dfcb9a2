#pragma once

#include <vector>

#include "robot_agent/mapping/grid/occupancy_grid.h"
#include "robot_agent/planning/grid_snapshot.h"

namespace murmur::planning {

/// Probabilities at which the mapping grid clamps its log-odds, slightly widened so that a
/// cell stored exactly at a clamp compares as known (InformationReward::Config's thresholds).
struct ClampThresholds {
  double known_free_below = 0.0;      ///< just above the lower clamp's probability
  double known_occupied_above = 1.0;  ///< just below the upper clamp's probability
};

/// The clamp thresholds of a mapping grid config (margin 1e-4 in probability).
ClampThresholds clampThresholds(const mapping::OccupancyGrid::Config& config);

/// Adapter from the mapping's sliding grid (Sec. IV-B) to the planner's GridSnapshot: the
/// snapshot covers the grid's current box (cell (0,0,0) = box().min), with p per cell from a
/// lookup table over the fixed-point log-odds (no exp per cell), unknown = 0.5. Holds only the
/// table: const methods are thread-safe.
class GridSnapshotBuilder {
 public:
  /// Builds the table for grids of this config (log-odds clamps and resolution).
  explicit GridSnapshotBuilder(const mapping::OccupancyGrid::Config& config);

  /// Fills `out` (reusing its storage) from `grid`, whose config must match the builder's.
  void fill(const mapping::OccupancyGrid& grid, GridSnapshot& out) const;
  /// A new snapshot of `grid`.
  GridSnapshot build(const mapping::OccupancyGrid& grid) const;
  /// Probability of fixed-point log-odds `q` exactly as OccupancyGrid::probability computes it.
  float probabilityOfRaw(int q) const;

 private:
  int min_q_;
  float resolution_m_;
  std::vector<float> probability_;  // indexed by q - min_q_
};

}  // namespace murmur::planning
