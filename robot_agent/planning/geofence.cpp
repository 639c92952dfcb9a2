#include "robot_agent/planning/geofence.h"

namespace murmur::planning {

bool insideGeofence(const GridSnapshot& snapshot, const Eigen::Vector3i& ijk, const Eigen::Vector3d& min_m,
                    const Eigen::Vector3d& max_m) {
  if (!hasGeofence(min_m, max_m)) return true;
  return centreInsideOnAxis(snapshot, 0, ijk.x(), min_m, max_m) && centreInsideOnAxis(snapshot, 1, ijk.y(), min_m, max_m) &&
         centreInsideOnAxis(snapshot, 2, ijk.z(), min_m, max_m);
}

void fenceOutside(GridSnapshot& snapshot, const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m) {
  if (!hasGeofence(min_m, max_m)) return;
  std::size_t index = 0;
  for (int z = 0; z < snapshot.dims.z(); ++z)
    for (int y = 0; y < snapshot.dims.y(); ++y) {
      const bool row_inside = centreInsideOnAxis(snapshot, 2, z, min_m, max_m) && centreInsideOnAxis(snapshot, 1, y, min_m, max_m);
      for (int x = 0; x < snapshot.dims.x(); ++x, ++index)
        if (!row_inside || !centreInsideOnAxis(snapshot, 0, x, min_m, max_m)) snapshot.occupancy[index] = 1.0F;
    }
}

}  // namespace murmur::planning
