#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include <Eigen/Core>

#include "robot_agent/mapping/grid/cell_box.h"

namespace murmur::mapping {

/// Exact voxel traversal (Amanatides & Woo 1987) of the segment a_W -> b_W clipped to `box`,
/// at `resolution_m`. Calls visit(x, y, z, storage_index, ends_here) once per cell crossed, in
/// order, where (x, y, z) is the global cell, storage_index its index in a circular buffer of
/// dimensions `buffer_size` (x fastest; index of g = sum_i (g_i mod size_i) * stride_i), and
/// ends_here is true only for the last cell and only if b_W lies inside the box (the last cell
/// is then the cell holding b_W). Returns false (no call) when the segment misses the box or
/// an endpoint is not finite.
///
/// The number of steps per axis is fixed in advance from the first and last cells, so the
/// walk always ends exactly in the last cell whatever the rounding. Crossing times are
/// recomputed from the boundary index (never accumulated), so the cell sequence is a function
/// of the segment alone and a walk clipped to a sub-box visits the same cells as the unclipped
/// walk inside it, except in measure-zero cases: a segment through a cell edge or corner
/// (simultaneous crossings, broken by the fixed axis order x < y < z) and an entry point within
/// rounding of such an edge on the clip face.
template <class Visit>
inline bool traverseSegment(const Eigen::Vector3f& a_W, const Eigen::Vector3f& b_W, float resolution_m,
                            const CellBox& box, const Eigen::Vector3i& buffer_size, Visit&& visit) {
  if (box.empty() || !a_W.allFinite() || !b_W.allFinite()) return false;
  const Eigen::Vector3f d = b_W - a_W;
  float inv_d[3];
  float t0 = 0.0F;
  float t1 = 1.0F;
  for (int i = 0; i < 3; ++i) {
    const float lo = static_cast<float>(box.min[i]) * resolution_m;
    const float hi = static_cast<float>(box.max[i]) * resolution_m;
    if (d[i] == 0.0F) {
      inv_d[i] = 0.0F;
      if (a_W[i] < lo || a_W[i] >= hi) return false;
      continue;
    }
    inv_d[i] = 1.0F / d[i];
    float ta = (lo - a_W[i]) * inv_d[i];
    float tb = (hi - a_W[i]) * inv_d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 <= t1)) return false;

  const float inv_res = 1.0F / resolution_m;
  auto floorToInt = [](float v) {  // std::floor without SSE4.1 is a library call
    v = std::min(std::max(v, -1e9F), 1e9F);  // keep the conversion defined; clamped to the box below
    const int i = static_cast<int>(v);
    return i - static_cast<int>(v < static_cast<float>(i));
  };
  const bool ends_here_t = t1 == 1.0F;
  int first[3];
  int last[3];
  bool end_inside = ends_here_t;
  for (int i = 0; i < 3; ++i) {
    const float pa = t0 == 0.0F ? a_W[i] : a_W[i] + t0 * d[i];
    const float pb = ends_here_t ? b_W[i] : a_W[i] + t1 * d[i];
    const int fa = floorToInt(pa * inv_res);
    const int fb = floorToInt(pb * inv_res);
    end_inside = end_inside && fb >= box.min[i] && fb < box.max[i];
    first[i] = std::min(std::max(fa, box.min[i]), box.max[i] - 1);
    last[i] = std::min(std::max(fb, box.min[i]), box.max[i] - 1);
  }
  const bool ends_here = end_inside;

  // Per axis: steps left, direction, next boundary index (as float: exact integers), and the
  // crossing time t = boundary * k - c with k = res / d, c = a / d.
  constexpr float kInf = std::numeric_limits<float>::infinity();
  int rem[3];
  int dir[3];
  float bnd[3];
  float k[3];
  float c[3];
  float t[3];
  for (int i = 0; i < 3; ++i) {
    const int diff = last[i] - first[i];
    rem[i] = diff >= 0 ? diff : -diff;
    dir[i] = diff >= 0 ? 1 : -1;
    k[i] = resolution_m * inv_d[i];
    c[i] = a_W[i] * inv_d[i];
    bnd[i] = static_cast<float>(first[i] + (dir[i] > 0 ? 1 : 0));
    t[i] = rem[i] > 0 ? bnd[i] * k[i] - c[i] : kInf;
  }
  // Storage position per axis, with the position where it wraps and the index jump there.
  const std::ptrdiff_t stride[3] = {1, buffer_size.x(), static_cast<std::ptrdiff_t>(buffer_size.x()) * buffer_size.y()};
  int pos[3];
  int wrap_at[3];
  int wrap_to[3];
  std::ptrdiff_t step_delta[3];
  std::ptrdiff_t wrap_delta[3];
  std::ptrdiff_t index = 0;
  for (int i = 0; i < 3; ++i) {
    const int n = buffer_size[i];
    const int r = first[i] % n;
    pos[i] = r < 0 ? r + n : r;
    index += pos[i] * stride[i];
    wrap_at[i] = dir[i] > 0 ? n : -1;
    wrap_to[i] = dir[i] > 0 ? 0 : n - 1;
    step_delta[i] = dir[i] * stride[i];
    wrap_delta[i] = (dir[i] > 0 ? -n : n) * stride[i];
  }
  int cx = first[0], cy = first[1], cz = first[2];
  int px = pos[0], py = pos[1], pz = pos[2];
  float tx = t[0], ty = t[1], tz = t[2];
  float bx = bnd[0], by = bnd[1], bz = bnd[2];
  int rx = rem[0], ry = rem[1], rz = rem[2];
  int steps = rx + ry + rz;
  while (steps-- > 0) {
    visit(cx, cy, cz, static_cast<std::size_t>(index), false);
    // Ties go to the lower axis. An axis with no step left has t = inf.
    if (tx <= ty && tx <= tz) {
      cx += dir[0];
      index += step_delta[0];
      if ((px += dir[0]) == wrap_at[0]) {
        px = wrap_to[0];
        index += wrap_delta[0];
      }
      bx += static_cast<float>(dir[0]);
      tx = --rx > 0 ? bx * k[0] - c[0] : kInf;
    } else if (ty <= tz) {
      cy += dir[1];
      index += step_delta[1];
      if ((py += dir[1]) == wrap_at[1]) {
        py = wrap_to[1];
        index += wrap_delta[1];
      }
      by += static_cast<float>(dir[1]);
      ty = --ry > 0 ? by * k[1] - c[1] : kInf;
    } else {
      cz += dir[2];
      index += step_delta[2];
      if ((pz += dir[2]) == wrap_at[2]) {
        pz = wrap_to[2];
        index += wrap_delta[2];
      }
      bz += static_cast<float>(dir[2]);
      tz = --rz > 0 ? bz * k[2] - c[2] : kInf;
    }
  }
  visit(cx, cy, cz, static_cast<std::size_t>(index), ends_here);
  return true;
}

/// traverseSegment with the buffer dimensions of `box` itself (for callers that only need cells).
template <class Visit>
inline bool traverseSegment(const Eigen::Vector3f& a_W, const Eigen::Vector3f& b_W, float resolution_m,
                            const CellBox& box, Visit&& visit) {
  return traverseSegment(a_W, b_W, resolution_m, box, Eigen::Vector3i(box.max - box.min), visit);
}

}  // namespace murmur::mapping
