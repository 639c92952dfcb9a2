#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "robot_agent/planning/grid_snapshot.h"

namespace murmur::planning {

/// Visits the cells of `grid` crossed by the ray origin_W + t dir_W, t in [0, max_range_m], in
/// order (Amanatides-Woo). `visit(index, t_in_m, t_out_m)` returns false to stop. `dir_W` must
/// be a unit vector. Rays starting outside the grid are clipped to its box.
template <class Visit>
void traverseRay(const GridSnapshot& grid, const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                 double max_range_m, Visit&& visit) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double h = grid.resolution_m;
  const Eigen::Vector3d lo = grid.origin_W;
  const Eigen::Vector3d hi = grid.origin_W + grid.dims.cast<double>() * h;
  // Slab clipping of the ray to the grid's box.
  double t0 = 0.0, t1 = max_range_m;
  for (int a = 0; a < 3; ++a) {
    if (dir_W[a] == 0.0) {
      if (origin_W[a] < lo[a] || origin_W[a] >= hi[a]) return;
      continue;
    }
    const double inv = 1.0 / dir_W[a];
    double ta = (lo[a] - origin_W[a]) * inv, tb = (hi[a] - origin_W[a]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 < t1)) return;
  const Eigen::Vector3d start = origin_W + dir_W * t0;
  Eigen::Vector3i cell = grid.cellOf(start);
  cell = cell.cwiseMax(Eigen::Vector3i::Zero()).cwiseMin(grid.dims - Eigen::Vector3i::Ones());
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  for (int a = 0; a < 3; ++a) {
    if (dir_W[a] > 0.0) {
      step[a] = 1;
      t_max[a] = (lo[a] + (cell[a] + 1) * h - origin_W[a]) / dir_W[a];
      t_delta[a] = h / dir_W[a];
    } else if (dir_W[a] < 0.0) {
      step[a] = -1;
      t_max[a] = (lo[a] + cell[a] * h - origin_W[a]) / dir_W[a];
      t_delta[a] = -h / dir_W[a];
    } else {
      step[a] = 0;
      t_max[a] = kInf;
      t_delta[a] = kInf;
    }
  }
  const std::int64_t stride[3] = {1, grid.dims.x(), std::int64_t{grid.dims.x()} * grid.dims.y()};
  std::int64_t index = grid.linear(cell);
  double t_in = t0;
  while (t_in < t1) {
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    const double t_out = std::min(t_max[a], t1);
    if (!visit(index, t_in, t_out)) return;
    cell[a] += step[a];
    if (cell[a] < 0 || cell[a] >= grid.dims[a]) return;
    index += step[a] * stride[a];
    t_in = t_max[a];
    t_max[a] += t_delta[a];
  }
}

}  // namespace murmur::planning
