#include "world_sim/render/camera_model.h"

#include <cmath>
#include <numbers>

namespace murmur::render {

void CameraModel::Config::validate(murmur::config::Issues& issues) const {
  issues.check(width > 0 && width <= 4096, "width", "must be in [1, 4096]");
  issues.check(height > 0 && height <= 4096, "height", "must be in [1, 4096]");
  issues.check(fx_px > 0.0 || (hfov_deg > 1.0 && hfov_deg < 179.0), "hfov_deg", "must be in (1, 179)");
  issues.check(fx_px <= 0.0 || fy_px > 0.0, "fy_px", "must be > 0 with explicit intrinsics");
  issues.check(max_range_m > 0.0 && max_range_m <= 65.535, "max_range_m", "must be in (0, 65.535]");
  issues.check(rate_hz > 0.0, "rate_hz", "must be > 0");
  issues.check(std::abs(mount_pitch_down_deg) <= 90.0, "mount_pitch_down_deg", "must be in [-90, 90]");
}

CameraModel CameraModel::fromFov(int width, int height, double hfov_rad, double max_range_m) {
  return CameraModel(sensor::PinholeCamera::fromFov(width, height, hfov_rad, max_range_m),
                     forwardCameraMount(Eigen::Vector3d::Zero(), 0.0));
}

CameraModel CameraModel::fromConfig(const Config& config) {
  CameraModel c = fromFov(config.width, config.height, config.hfov_deg * std::numbers::pi / 180.0, config.max_range_m);
  if (config.fx_px > 0.0) {
    c.fx = config.fx_px;
    c.fy = config.fy_px;
    c.cx = config.cx_px;
    c.cy = config.cy_px;
  }
  c.T_B_C = forwardCameraMount(config.mount_position_m, config.mount_pitch_down_deg * std::numbers::pi / 180.0);
  return c;
}

Eigen::Isometry3d forwardCameraMount(const Eigen::Vector3d& p_B_C, double pitch_down_rad) {
  Eigen::Matrix3d R_level;  // columns: C's x (right) = -y_B, y (down) = -z_B, z (forward) = x_B
  R_level << 0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 0.0, -1.0, 0.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // A positive rotation about y_B (left) turns the forward axis downwards.
  T.linear() = Eigen::AngleAxisd(pitch_down_rad, Eigen::Vector3d::UnitY()).toRotationMatrix() * R_level;
  T.translation() = p_B_C;
  return T;
}

Eigen::Isometry3d bodyPose(const Eigen::Vector3d& p_W_B, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = p_W_B;
  return T;
}

}  // namespace murmur::render
