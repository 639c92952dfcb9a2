#pragma once

#include <Eigen/Core>

namespace murmur::geometry {

/// Axis-aligned box of grid cells in global integer cell coordinates, half-open [min, max).
/// Global cell (i, j, k) covers [i, i+1) x [j, j+1) x [k, k+1) times the resolution in W.
struct CellBox {
  Eigen::Vector3i min = Eigen::Vector3i::Zero();  ///< first cell, inclusive
  Eigen::Vector3i max = Eigen::Vector3i::Zero();  ///< one past the last cell

  /// True when the box holds no cell.
  bool empty() const { return (max.array() <= min.array()).any(); }
  /// Number of cells in the box (0 when empty).
  long long volume() const {
    if (empty()) return 0;
    const Eigen::Vector3i d = max - min;
    return static_cast<long long>(d.x()) * d.y() * d.z();
  }
  /// True when `cell` lies inside the box.
  bool contains(const Eigen::Vector3i& cell) const {
    return (cell.array() >= min.array()).all() && (cell.array() < max.array()).all();
  }
  /// Intersection of two boxes (possibly empty).
  CellBox intersect(const CellBox& o) const { return CellBox{min.cwiseMax(o.min), max.cwiseMin(o.max)}; }
};

}  // namespace murmur::geometry
