#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "common/geometry/voxel_traversal.h"
#include "robot_agent/planning/grid_snapshot.h"

namespace murmur::planning {

/// Visits the cells of `grid` crossed by the ray origin_W + t dir_W, t in [0, max_range_m], in
/// order (the common Amanatides-Woo walk, geometry::traverseSegment). `visit(index, t_in_m,
/// t_out_m)` returns false to stop. `dir_W` must be a unit vector. Rays starting outside the
/// grid are clipped to its box.
template <class Visit>
void traverseRay(const GridSnapshot& grid, const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                 double max_range_m, Visit&& visit) {
  if (!(max_range_m > 0.0)) return;
  const Eigen::Vector3d a = origin_W - grid.origin_W;  // the walk's cells start at the grid's corner
  const Eigen::Vector3d b = a + dir_W * max_range_m;
  geometry::traverseSegment(a, b, grid.resolution_m, geometry::CellBox{Eigen::Vector3i::Zero(), grid.dims}, grid.dims,
                            [&](const geometry::CellStep<double>& s) {
                              return visit(static_cast<std::int64_t>(s.index), s.t_in * max_range_m,
                                           s.t_out * max_range_m);
                            });
}

}  // namespace murmur::planning
