#pragma once

#include <Eigen/Core>

#include "robot_agent/planning/grid_snapshot.h"

namespace murmur::planning {

/// True when [min_m, max_m] is a geofence: min <= max on every axis (min > max means none).
inline bool hasGeofence(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m) {
  return (min_m.array() <= max_m.array()).all();
}

/// True if the centre of cell `i` along `axis` of the snapshot lies in [min_m, max_m] on that
/// axis (closed interval, frame W). The one test behind fenceOutside and insideGeofence.
inline bool centreInsideOnAxis(const GridSnapshot& snapshot, int axis, int i, const Eigen::Vector3d& min_m,
                               const Eigen::Vector3d& max_m) {
  const double c = snapshot.origin_W[axis] + (i + 0.5) * snapshot.resolution_m;
  return c >= min_m[axis] && c <= max_m[axis];
}

/// True if cell ijk's centre lies inside the geofence [min_m, max_m]; always true without one.
bool insideGeofence(const GridSnapshot& snapshot, const Eigen::Vector3i& ijk, const Eigen::Vector3d& min_m,
                    const Eigen::Vector3d& max_m);

/// Marks every cell whose centre lies outside the geofence [min_m, max_m] occupied (p = 1), so
/// that the safe set keeps the robot inside it; leaves the snapshot unchanged without a fence.
void fenceOutside(GridSnapshot& snapshot, const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m);

}  // namespace murmur::planning
