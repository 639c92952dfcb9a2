#pragma once

#include <Eigen/Core>

#include "common/geometry/cell_box.h"

namespace murmur::mapping {

/// Closed axis-aligned box in W, metres.
struct Aabb {
  Eigen::Vector3f min_W = Eigen::Vector3f::Zero();
  Eigen::Vector3f max_W = Eigen::Vector3f::Zero();

  /// True when the two closed boxes share at least one point.
  bool intersects(const Aabb& o) const {
    return (min_W.array() <= o.max_W.array()).all() && (o.min_W.array() <= max_W.array()).all();
  }
  /// Smallest box holding both.
  Aabb merged(const Aabb& o) const { return Aabb{min_W.cwiseMin(o.min_W), max_W.cwiseMax(o.max_W)}; }
  /// The box grown by `margin_m` on every side.
  Aabb inflated(float margin_m) const {
    return Aabb{(min_W.array() - margin_m).matrix(), (max_W.array() + margin_m).matrix()};
  }
  /// The region of W a box of cells of `resolution_m` covers.
  static Aabb ofCells(const geometry::CellBox& cells, float resolution_m) {
    return Aabb{cells.min.cast<float>() * resolution_m, cells.max.cast<float>() * resolution_m};
  }
};

}  // namespace murmur::mapping
