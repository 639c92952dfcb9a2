#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "robot_agent/mapping/grid/cell_box.h"

namespace murmur::mapping {

/// Exact voxel traversal (Amanatides & Woo 1987) of the segment a_W -> b_W clipped to `box`,
/// at `resolution_m`. Calls walker.start(first_cell) once, then walker.visit(false) and
/// walker.step(axis, dir) alternately for every cell boundary crossed, and finally
/// walker.visit(ends_here) for the last cell, where ends_here is true iff b_W lies inside
/// the box (the last cell is then the cell holding b_W). Returns false (no call) when the
/// segment misses the box.
///
/// The number of steps per axis is fixed in advance from the first and last cells, so the
/// walk always ends exactly in the last cell whatever the rounding. Crossing times are
/// recomputed from the boundary index and a_W (never accumulated), so the cell sequence is a
/// function of the segment alone and a walk clipped to a sub-box visits the same cells as the
/// unclipped walk inside it, except in measure-zero cases: a segment through a cell edge or
/// corner (simultaneous crossings, broken by the fixed axis order x < y < z) and an entry
/// point within rounding of such an edge on the clip face.
template <class Walker>
inline bool traverseSegment(const Eigen::Vector3f& a_W, const Eigen::Vector3f& b_W, float resolution_m,
                            const CellBox& box, Walker& walker) {
  if (box.empty()) return false;
  const Eigen::Vector3f d = b_W - a_W;
  float t0 = 0.0F;
  float t1 = 1.0F;
  for (int i = 0; i < 3; ++i) {
    const float lo = static_cast<float>(box.min[i]) * resolution_m;
    const float hi = static_cast<float>(box.max[i]) * resolution_m;
    if (d[i] == 0.0F) {
      if (a_W[i] < lo || a_W[i] >= hi) return false;
      continue;
    }
    const float inv = 1.0F / d[i];
    float ta = (lo - a_W[i]) * inv;
    float tb = (hi - a_W[i]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 <= t1)) return false;

  const float inv_res = 1.0F / resolution_m;
  const Eigen::Vector3i hi_cell = box.max - Eigen::Vector3i::Ones();
  auto cellAt = [&](const Eigen::Vector3f& p) {
    Eigen::Vector3i c;
    for (int i = 0; i < 3; ++i) c[i] = static_cast<int>(std::floor(p[i] * inv_res));
    return c;
  };
  Eigen::Vector3i first = (t0 == 0.0F) ? cellAt(a_W) : cellAt(a_W + t0 * d);
  first = first.cwiseMax(box.min).cwiseMin(hi_cell);
  Eigen::Vector3i last = (t1 == 1.0F) ? cellAt(b_W) : cellAt(a_W + t1 * d);
  const bool ends_here = (t1 == 1.0F) && box.contains(last);
  last = last.cwiseMax(box.min).cwiseMin(hi_cell);

  int remaining[3];
  int dir[3];
  float t_max[3];
  float inv_d[3];
  int boundary[3];
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 3; ++i) {
    const int diff = last[i] - first[i];
    remaining[i] = diff >= 0 ? diff : -diff;
    dir[i] = diff >= 0 ? 1 : -1;
    inv_d[i] = d[i] != 0.0F ? 1.0F / d[i] : 0.0F;
    boundary[i] = first[i] + (dir[i] > 0 ? 1 : 0);
    t_max[i] = remaining[i] > 0 ? (static_cast<float>(boundary[i]) * resolution_m - a_W[i]) * inv_d[i] : kInf;
  }
  walker.start(first);
  int steps = remaining[0] + remaining[1] + remaining[2];
  while (steps-- > 0) {
    walker.visit(false);
    const int axis = t_max[0] <= t_max[1] ? (t_max[0] <= t_max[2] ? 0 : 2) : (t_max[1] <= t_max[2] ? 1 : 2);
    walker.step(axis, dir[axis]);
    if (--remaining[axis] == 0) {
      t_max[axis] = kInf;
    } else {
      boundary[axis] += dir[axis];
      t_max[axis] = (static_cast<float>(boundary[axis]) * resolution_m - a_W[axis]) * inv_d[axis];
    }
  }
  walker.visit(ends_here);
  return true;
}

}  // namespace murmur::mapping
