#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

namespace murmur::monitor {

/// The cells of an evaluation grid: cell (i, j, k) spans origin_W + [i, i + 1] x [j, j + 1] x
/// [k, k + 1] times resolution_m, frame W, for 0 <= i < dims[0] (and so on); its index is
/// i + dims[0] (j + dims[1] k), x fastest, as in EvaluationGrid. Plain value type.
struct CellLattice {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  ///< minimum corner of cell (0, 0, 0)
  double resolution_m = 0.1;                            ///< cell edge
  std::array<long, 3> dims{};                           ///< cells per axis

  /// Number of cells.
  std::size_t cellCount() const {
    return static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]) * static_cast<std::size_t>(dims[2]);
  }
  /// Volume of one cell, cubic metres.
  double cellVolume_m3() const { return resolution_m * resolution_m * resolution_m; }
  /// Index of cell (i, j, k) (which must be inside).
  std::size_t index(long i, long j, long k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(dims[0]) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(dims[1]) * static_cast<std::size_t>(k));
  }
  /// (i, j, k) of a cell index.
  std::array<long, 3> cellOf(std::size_t index) const {
    const auto nx = static_cast<std::size_t>(dims[0]);
    const auto ny = static_cast<std::size_t>(dims[1]);
    return {static_cast<long>(index % nx), static_cast<long>((index / nx) % ny), static_cast<long>(index / (nx * ny))};
  }
  /// True when (i, j, k) is a cell of the lattice.
  bool contains(long i, long j, long k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims[0] && j < dims[1] && k < dims[2];
  }
  /// Centre of cell (i, j, k), frame W. Every user computes a centre through this one function, so
  /// the reachable set and its brute-force oracle see bit-identical points.
  Eigen::Vector3d centre_W(long i, long j, long k) const {
    return origin_W + resolution_m * Eigen::Vector3d(static_cast<double>(i) + 0.5, static_cast<double>(j) + 0.5,
                                                     static_cast<double>(k) + 0.5);
  }
  /// (i, j, k) of the cell containing p_W (possibly outside the lattice).
  std::array<long, 3> cellContaining(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d c = (p_W - origin_W) / resolution_m;
    return {static_cast<long>(std::floor(c.x())), static_cast<long>(std::floor(c.y())), static_cast<long>(std::floor(c.z()))};
  }
};

}  // namespace murmur::monitor
