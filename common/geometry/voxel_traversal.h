#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <type_traits>

#include <Eigen/Core>

#include "common/geometry/cell_box.h"

namespace murmur::geometry {

/// One cell of a walk (traverseSegment).
template <class T>
struct CellStep {
  int x = 0, y = 0, z = 0;  ///< global cell
  std::size_t index = 0;    ///< storage index of the cell in the walk's circular buffer
  T t_in = 0;               ///< segment parameter in [0, 1] where the walk enters the cell
  T t_out = 0;              ///< ... and where it leaves it (the clipped end for the last cell)
  bool last = false;        ///< the walk's last cell
  bool ends_here = false;   ///< last, and the segment's end lies inside the box (the cell holds it)
};

/// Exact voxel traversal (Amanatides & Woo 1987) of the segment a -> b clipped to `box`, at
/// `resolution` (cell (i, j, k) spans [i, i+1) x [j, j+1) x [k, k+1) times it; callers with
/// another origin pass coordinates relative to it). Calls visit(const CellStep<T>&) once per
/// cell crossed, in order; a visit returning bool stops the walk with false. The storage index
/// is that of a circular buffer of dimensions `buffer_size` (x fastest; index of g =
/// sum_i (g_i mod size_i) * stride_i): a plain grid passes its dimensions with a box at the
/// origin. Returns false (no call) when the segment misses the box or an endpoint is not finite.
///
/// The number of steps per axis is fixed in advance from the first and last cells, so the
/// walk always ends exactly in the last cell whatever the rounding. Crossing times are
/// recomputed from the boundary index (never accumulated), so the cell sequence is a function
/// of the segment alone and a walk clipped to a sub-box visits the same cells as the unclipped
/// walk inside it, except in measure-zero cases: a segment through a cell edge or corner
/// (simultaneous crossings, broken by the fixed axis order x < y < z) and an entry point within
/// rounding of such an edge on the clip face.
template <class T, class Visit>
inline bool traverseSegment(const Eigen::Matrix<T, 3, 1>& a, const Eigen::Matrix<T, 3, 1>& b, T resolution,
                            const CellBox& box, const Eigen::Vector3i& buffer_size, Visit&& visit) {
  if (box.empty() || !a.allFinite() || !b.allFinite()) return false;
  const Eigen::Matrix<T, 3, 1> d = b - a;
  T inv_d[3];
  T t0 = 0;
  T t1 = 1;
  for (int i = 0; i < 3; ++i) {
    const T lo = static_cast<T>(box.min[i]) * resolution;
    const T hi = static_cast<T>(box.max[i]) * resolution;
    if (d[i] == T(0)) {
      inv_d[i] = 0;
      if (a[i] < lo || a[i] >= hi) return false;
      continue;
    }
    inv_d[i] = T(1) / d[i];
    T ta = (lo - a[i]) * inv_d[i];
    T tb = (hi - a[i]) * inv_d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 <= t1)) return false;

  const T inv_res = T(1) / resolution;
  auto floorToInt = [](T v) {  // std::floor without SSE4.1 is a library call
    v = std::min(std::max(v, T(-1e9)), T(1e9));  // keep the conversion defined; clamped to the box below
    const int i = static_cast<int>(v);
    return i - static_cast<int>(v < static_cast<T>(i));
  };
  const bool ends_here_t = t1 == T(1);
  int first[3];
  int last[3];
  bool end_inside = ends_here_t;
  for (int i = 0; i < 3; ++i) {
    const T pa = t0 == T(0) ? a[i] : a[i] + t0 * d[i];
    const T pb = ends_here_t ? b[i] : a[i] + t1 * d[i];
    const int fa = floorToInt(pa * inv_res);
    const int fb = floorToInt(pb * inv_res);
    end_inside = end_inside && fb >= box.min[i] && fb < box.max[i];
    first[i] = std::min(std::max(fa, box.min[i]), box.max[i] - 1);
    last[i] = std::min(std::max(fb, box.min[i]), box.max[i] - 1);
  }

  // Per axis: steps left, direction, next boundary index (as T: exact integers), and the
  // crossing time t = boundary * k - c with k = res / d, c = a / d.
  constexpr T kInf = std::numeric_limits<T>::infinity();
  int rem[3];
  int dir[3];
  T bnd[3];
  T k[3];
  T c[3];
  T t[3];
  for (int i = 0; i < 3; ++i) {
    const int diff = last[i] - first[i];
    rem[i] = diff >= 0 ? diff : -diff;
    dir[i] = diff >= 0 ? 1 : -1;
    k[i] = resolution * inv_d[i];
    c[i] = a[i] * inv_d[i];
    bnd[i] = static_cast<T>(first[i] + (dir[i] > 0 ? 1 : 0));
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
  CellStep<T> s;
  s.x = first[0];
  s.y = first[1];
  s.z = first[2];
  s.t_in = t0;
  int px = pos[0], py = pos[1], pz = pos[2];
  T tx = t[0], ty = t[1], tz = t[2];
  T bx = bnd[0], by = bnd[1], bz = bnd[2];
  int rx = rem[0], ry = rem[1], rz = rem[2];
  int steps = rx + ry + rz;
  // Calls visit; true when the walk goes on.
  const auto emit = [&]() {
    s.index = static_cast<std::size_t>(index);
    if constexpr (std::is_same_v<decltype(visit(s)), bool>) {
      return visit(s);
    } else {
      visit(s);
      return true;
    }
  };
  while (steps-- > 0) {
    // Ties go to the lower axis. An axis with no step left has t = inf.
    if (tx <= ty && tx <= tz) {
      s.t_out = tx;
      if (!emit()) return true;
      s.x += dir[0];
      index += step_delta[0];
      if ((px += dir[0]) == wrap_at[0]) {
        px = wrap_to[0];
        index += wrap_delta[0];
      }
      bx += static_cast<T>(dir[0]);
      tx = --rx > 0 ? bx * k[0] - c[0] : kInf;
    } else if (ty <= tz) {
      s.t_out = ty;
      if (!emit()) return true;
      s.y += dir[1];
      index += step_delta[1];
      if ((py += dir[1]) == wrap_at[1]) {
        py = wrap_to[1];
        index += wrap_delta[1];
      }
      by += static_cast<T>(dir[1]);
      ty = --ry > 0 ? by * k[1] - c[1] : kInf;
    } else {
      s.t_out = tz;
      if (!emit()) return true;
      s.z += dir[2];
      index += step_delta[2];
      if ((pz += dir[2]) == wrap_at[2]) {
        pz = wrap_to[2];
        index += wrap_delta[2];
      }
      bz += static_cast<T>(dir[2]);
      tz = --rz > 0 ? bz * k[2] - c[2] : kInf;
    }
    s.t_in = s.t_out;
  }
  s.t_out = t1;
  s.last = true;
  s.ends_here = end_inside;
  emit();
  return true;
}

/// traverseSegment with the buffer dimensions of `box` itself (for callers that only need cells).
template <class T, class Visit>
inline bool traverseSegment(const Eigen::Matrix<T, 3, 1>& a, const Eigen::Matrix<T, 3, 1>& b, T resolution,
                            const CellBox& box, Visit&& visit) {
  return traverseSegment(a, b, resolution, box, Eigen::Vector3i(box.max - box.min), visit);
}

}  // namespace murmur::geometry
