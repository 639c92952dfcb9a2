#pragma once

#include <algorithm>
#include <optional>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace murmur::monitor {

/// Parameter interval [t0, t1] within [0, 1] of the segment a + t (b - a) that lies inside box
/// (closed), by the slab method; std::nullopt when the segment misses the box.
inline std::optional<std::pair<double, double>> clipSegmentToBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                                 const Eigen::AlignedBox3d& box) {
  double t0 = 0.0;
  double t1 = 1.0;
  const Eigen::Vector3d d = b - a;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (a[i] < box.min()[i] || a[i] > box.max()[i]) return std::nullopt;
      continue;
    }
    double lo = (box.min()[i] - a[i]) / d[i];
    double hi = (box.max()[i] - a[i]) / d[i];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
    if (t0 > t1) return std::nullopt;
  }
  return std::make_pair(t0, t1);
}

}  // namespace murmur::monitor
