#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <limits>

#include <Eigen/Core>

namespace murmur::monitor {

/// Cell of a point given in cell units (cell k of an axis spans [k, k + 1)), clamped to [0, dims).
inline std::array<long, 3> cellOf(const Eigen::Vector3d& p_cells, const std::array<long, 3>& dims) {
  std::array<long, 3> c{};
  for (int i = 0; i < 3; ++i) {
    const auto a = static_cast<std::size_t>(i);
    c[a] = std::clamp(static_cast<long>(std::floor(p_cells[i])), 0L, dims[a] - 1);
  }
  return c;
}

/// Visits, in order, the cells of a dims[0] x dims[1] x dims[2] grid that the segment from a to b
/// (both inside the grid, in cell units) crosses, from a's cell up to but excluding b's cell (as
/// OctoMap's computeRayKeys), by Amanatides and Woo's 3D DDA. visit(index) gets the linear index
/// x + dims[0] (y + dims[1] z). Returns the index of b's cell.
template <class Visit>
std::size_t traverseCells(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::array<long, 3>& dims,
                          Visit&& visit) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const std::array<long, 3> c = cellOf(a, dims);
  const std::array<long, 3> end = cellOf(b, dims);
  const std::array<long, 3> stride{1, dims[0], dims[0] * dims[1]};
  const Eigen::Vector3d d = b - a;
  std::array<long, 3> step{};
  std::array<double, 3> t_max{};
  std::array<double, 3> t_delta{};
  long index = 0;
  long remaining = 0;  // steps to the end cell along a monotone path
  for (std::size_t i = 0; i < 3; ++i) {
    const int k = static_cast<int>(i);
    index += c[i] * stride[i];
    remaining += std::labs(end[i] - c[i]);
    step[i] = end[i] > c[i] ? 1 : (end[i] < c[i] ? -1 : 0);
    if (step[i] == 0 || d[k] == 0.0) {
      step[i] = 0;
      t_max[i] = kInf;
      t_delta[i] = kInf;
    } else {
      const double boundary = step[i] > 0 ? static_cast<double>(c[i] + 1) : static_cast<double>(c[i]);
      t_max[i] = (boundary - a[k]) / d[k];
      t_delta[i] = 1.0 / std::abs(d[k]);
    }
  }
  // Scalars rather than indexed arrays: the loop stays in registers (it is most of a frame's cost).
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  const long sx = step[0] * stride[0], sy = step[1] * stride[1], sz = step[2] * stride[2];
  long nx = std::labs(end[0] - c[0]), ny = std::labs(end[1] - c[1]), nz = std::labs(end[2] - c[2]);
  // Each axis steps exactly as often as its cell distance to the end cell (rounding can then not
  // overshoot): an axis that has done its steps drops out with t = infinity.
  if (nx == 0) tx = kInf;
  if (ny == 0) ty = kInf;
  if (nz == 0) tz = kInf;
  for (; remaining > 0; --remaining) {
    visit(static_cast<std::size_t>(index));
    if (tx <= ty && tx <= tz) {
      index += sx;
      tx = --nx == 0 ? kInf : tx + t_delta[0];
    } else if (ty <= tz) {
      index += sy;
      ty = --ny == 0 ? kInf : ty + t_delta[1];
    } else {
      index += sz;
      tz = --nz == 0 ? kInf : tz + t_delta[2];
    }
  }
  return static_cast<std::size_t>(end[0] * stride[0] + end[1] * stride[1] + end[2] * stride[2]);
}

}  // namespace murmur::monitor
