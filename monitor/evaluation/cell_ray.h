#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include "common/geometry/voxel_traversal.h"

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
/// OctoMap's computeRayKeys), by the common Amanatides-Woo walk (geometry::traverseSegment).
/// visit(index) gets the linear index x + dims[0] (y + dims[1] z). Returns the index of b's cell.
template <class Visit>
std::size_t traverseCells(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::array<long, 3>& dims,
                          Visit&& visit) {
  const Eigen::Vector3i size(static_cast<int>(dims[0]), static_cast<int>(dims[1]), static_cast<int>(dims[2]));
  std::size_t end = 0;
  geometry::traverseSegment(a, b, 1.0, geometry::CellBox{Eigen::Vector3i::Zero(), size}, size,
                            [&](const geometry::CellStep<double>& s) {
                              if (s.last) end = s.index;
                              else visit(s.index);
                            });
  return end;
}

}  // namespace murmur::monitor
