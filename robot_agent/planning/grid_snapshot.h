#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace murmur::planning {

/// Dense 3D occupancy probabilities that the planner reads (an adapter fills it from the
/// local map). Cell (i, j, k) covers [origin_W + (i, j, k) * resolution_m, + resolution_m)
/// in frame W; x varies fastest in `occupancy`. 0 = free, 1 = occupied, 0.5 = unknown.
struct GridSnapshot {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  ///< min corner of cell (0, 0, 0), metres
  double resolution_m = 0.1;                            ///< cell edge length
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();       ///< cells along x, y, z
  std::vector<float> occupancy;                         ///< dims.prod() probabilities

  /// A grid of the given size with every cell set to `p`.
  static GridSnapshot filled(const Eigen::Vector3d& origin_W, double resolution_m, const Eigen::Vector3i& dims,
                             float p);

  /// Number of cells.
  std::int64_t size() const { return std::int64_t{dims.x()} * dims.y() * dims.z(); }
  /// True if the index triple lies in the grid.
  bool contains(const Eigen::Vector3i& ijk) const {
    return (ijk.array() >= 0).all() && (ijk.array() < dims.array()).all();
  }
  /// Linear index of an in-grid cell.
  std::int64_t linear(const Eigen::Vector3i& ijk) const {
    return ijk.x() + std::int64_t{dims.x()} * (ijk.y() + std::int64_t{dims.y()} * ijk.z());
  }
  /// Index triple of a linear index.
  Eigen::Vector3i unlinear(std::int64_t index) const;
  /// Centre of a cell in frame W (the cell need not be in the grid).
  Eigen::Vector3d cellCenter_W(const Eigen::Vector3i& ijk) const {
    return origin_W + (ijk.cast<double>().array() + 0.5).matrix() * resolution_m;
  }
  /// Cell containing a point of frame W (may lie outside the grid).
  Eigen::Vector3i cellOf(const Eigen::Vector3d& p_W) const;
  /// Linear index of the cell containing p_W, or std::nullopt outside the grid.
  std::optional<std::int64_t> indexOf(const Eigen::Vector3d& p_W) const;
  /// True if p_W lies in the grid's box.
  bool containsPoint(const Eigen::Vector3d& p_W) const { return indexOf(p_W).has_value(); }
  /// Calls f(index triple, occupancy of the cell) for every in-grid cell whose centre lies
  /// within radius_m of centre_W.
  template <class F>
  void forEachCellIndexInBall(const Eigen::Vector3d& centre_W, double radius_m, F&& f) {
    const int reach = static_cast<int>(std::ceil(radius_m / resolution_m)) + 1;
    const Eigen::Vector3i c = cellOf(centre_W);
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const Eigen::Vector3i ijk = c + Eigen::Vector3i(dx, dy, dz);
          if (contains(ijk) && (cellCenter_W(ijk) - centre_W).norm() <= radius_m)
            f(ijk, occupancy[static_cast<std::size_t>(linear(ijk))]);
        }
  }
  /// Calls f(occupancy of the cell) for every in-grid cell whose centre lies within radius_m
  /// of centre_W.
  template <class F>
  void forEachCellInBall(const Eigen::Vector3d& centre_W, double radius_m, F&& f) {
    forEachCellIndexInBall(centre_W, radius_m, [&f](const Eigen::Vector3i&, float& p) { f(p); });
  }
};

}  // namespace murmur::planning
