#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "robot_agent/fulldata/global_occupancy_grid.h"
#include "robot_agent/mapping/grid/beam_batch.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"

namespace murmur::fulldata {

/// What one move of the cut did.
struct CutMoveStats {
  long long cells_exposed = 0;   ///< cells that entered the box
  long long cells_refilled = 0;  ///< of those, known in the global grid and copied
  long long unreachable = 0;     ///< global values the copy could not reproduce (0 unless configs differ)
};

/// The local grid the planner consumes (a mapping::OccupancyGrid, as in E1), kept equal to
/// the global grid inside its box: beams go into both, and the cells entering the box when it
/// slides are copied from the global grid. OccupancyGrid has no cell setter, so a copy applies
/// to the (unknown) cell the shortest sequence of single-cell hit/miss updates that reaches the
/// global value, found once by a search over the clamped fixed-point values. Not thread-safe.
class LocalGridCut {
 public:
  /// A cut of box size and cell arithmetic `config` (that of the global grid), centred on 0.
  explicit LocalGridCut(const mapping::OccupancyGrid::Config& config);

  /// Re-centres on `center_W` and fills the cells that entered from `global`.
  CutMoveStats moveTo(const Eigen::Vector3f& center_W, const GlobalOccupancyGrid& global);
  /// Integrates a batch (call with the same batch as the global grid's integrate).
  void integrate(const mapping::BeamBatch& beams) { grid_.integrate(beams); }
  /// The local grid.
  const mapping::OccupancyGrid& grid() const { return grid_; }
  /// Single-cell updates needed to reach fixed-point value `q` from unknown (-1: unreachable).
  int updatesToReach(int q) const;

 private:
  /// Sets a cell that is unknown in the grid to `q`; false if `q` is unreachable.
  bool setFromUnknown(const Eigen::Vector3i& cell, int q);

  mapping::OccupancyGrid grid_;
  int min_q_;
  std::vector<std::uint64_t> path_bits_;  // per q - min_q_: bit i set = update i is a hit
  std::vector<std::int8_t> path_length_;  // per q - min_q_: number of updates, -1 unreachable
  std::vector<std::int16_t> scratch_;     // a slab copied from the global grid
};

}  // namespace murmur::fulldata
