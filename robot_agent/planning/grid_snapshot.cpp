#include "robot_agent/planning/grid_snapshot.h"

#include <cassert>
#include <cmath>

namespace murmur::planning {

GridSnapshot GridSnapshot::filled(const Eigen::Vector3d& origin_W, double resolution_m, const Eigen::Vector3i& dims,
                                  float p) {
  assert(resolution_m > 0.0 && (dims.array() >= 0).all());
  GridSnapshot g;
  g.origin_W = origin_W;
  g.resolution_m = resolution_m;
  g.dims = dims;
  g.occupancy.assign(static_cast<std::size_t>(g.size()), p);
  return g;
}

Eigen::Vector3i GridSnapshot::unlinear(std::int64_t index) const {
  const std::int64_t nx = dims.x(), nxy = nx * dims.y();
  const auto k = static_cast<int>(index / nxy);
  const std::int64_t rest = index - k * nxy;
  return {static_cast<int>(rest % nx), static_cast<int>(rest / nx), k};
}

Eigen::Vector3i GridSnapshot::cellOf(const Eigen::Vector3d& p_W) const {
  // Clamped so that far-away points cannot overflow the integer conversion.
  const Eigen::Vector3d q = ((p_W - origin_W) / resolution_m).cwiseMax(-1e9).cwiseMin(1e9);
  return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())),
          static_cast<int>(std::floor(q.z()))};
}

std::optional<std::int64_t> GridSnapshot::indexOf(const Eigen::Vector3d& p_W) const {
  if (!p_W.allFinite()) return std::nullopt;
  const Eigen::Vector3i ijk = cellOf(p_W);
  if (!contains(ijk)) return std::nullopt;
  return linear(ijk);
}

}  // namespace murmur::planning
