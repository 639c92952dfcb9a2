#include "robot_agent/planning/camera_model.h"

#include <cmath>

namespace murmur::planning {

void CameraModel::Config::validate(config::Issues& issues) const {
  issues.check(width_px > 0, "width_px", "must be > 0");
  issues.check(height_px > 0, "height_px", "must be > 0");
  issues.check(horizontal_fov_rad > 0.0 && horizontal_fov_rad < 3.1, "horizontal_fov_rad", "must be in (0, 3.1)");
  issues.check(max_range_m > 0.0, "max_range_m", "must be > 0");
  issues.check(beam_stride_px > 0, "beam_stride_px", "must be > 0");
}

CameraModel::CameraModel(Config config) : config_(config) {
  const sensor::PinholeCamera camera = sensor::PinholeCamera::fromFov(config_.width_px, config_.height_px,
                                                                      config_.horizontal_fov_rad, config_.max_range_m);
  const int s = config_.beam_stride_px;
  // Pixel centres u + 0.5 of the subsampled lattice, offset so it is centred in the image.
  const int u0 = (config_.width_px - 1 - ((config_.width_px - 1) / s) * s) / 2;
  const int v0 = (config_.height_px - 1 - ((config_.height_px - 1) / s) * s) / 2;
  for (int v = v0; v < config_.height_px; v += s) {
    for (int u = u0; u < config_.width_px; u += s) {
      const Eigen::Vector3d ray_C = camera.ray_C(u, v);
      const Eigen::Vector3d d(ray_C.z(), -ray_C.x(), -ray_C.y());  // C (x right, y down, z forward) in B (FLU)
      directions_B_.push_back(d.normalized());
    }
  }
}

}  // namespace murmur::planning
