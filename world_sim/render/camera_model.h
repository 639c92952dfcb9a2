#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/config/config_issues.h"
#include "common/sensor/pinhole_camera.h"

namespace murmur::render {

/// The depth camera world_sim renders: the one pinhole model (sensor::PinholeCamera, conventions
/// of idl/depth_frame.idl) with its mounting on the body. The body frame B is x forward, y left,
/// z up.
struct CameraModel : sensor::PinholeCamera {
  struct Config {
    int width = 160;                ///< pixels
    int height = 120;               ///< pixels
    double hfov_deg = 90.0;         ///< horizontal field of view, used when fx_px <= 0
    double fx_px = 0.0;             ///< explicit intrinsics when > 0 (then fy_px, cx_px, cy_px too)
    double fy_px = 0.0;             ///< vertical focal length (with fx_px > 0)
    double cx_px = 0.0;             ///< principal point, column (with fx_px > 0)
    double cy_px = 0.0;             ///< principal point, row (with fx_px > 0)
    double max_range_m = 10.0;      ///< on depth z, at most 65.535 m (uint16 millimetres)
    double rate_hz = 10.0;          ///< frames per simulated second
    Eigen::Vector3d mount_position_m{0.1, 0.0, 0.0};  ///< camera centre in B
    double mount_pitch_down_deg = 0.0;  ///< forward-facing, tilted down by this angle

    template <class V>
    void visitFields(V& v) {
      v("width", width); v("height", height); v("hfov_deg", hfov_deg); v("fx_px", fx_px); v("fy_px", fy_px);
      v("cx_px", cx_px); v("cy_px", cy_px); v("max_range_m", max_range_m); v("rate_hz", rate_hz);
      v("mount_position_m", mount_position_m); v("mount_pitch_down_deg", mount_pitch_down_deg);
    }
    void validate(murmur::config::Issues& issues) const;
  };

  /// 160 x 120 pixels, 90 degrees, 10 m, mounted at the body origin.
  CameraModel() : sensor::PinholeCamera{160, 120, 80.0, 80.0, 80.0, 60.0, 10.0} {}
  /// `intrinsics` mounted at `mount` (the optical frame in B).
  CameraModel(const sensor::PinholeCamera& intrinsics, const Eigen::Isometry3d& mount)
      : sensor::PinholeCamera(intrinsics), T_B_C(mount) {}

  Eigen::Isometry3d T_B_C = Eigen::Isometry3d::Identity();  ///< optical frame in the body frame

  /// Intrinsics and mounting from a config (square pixels and centred principal point from the FOV).
  static CameraModel fromConfig(const Config& config);
  /// Centred principal point, square pixels, forward-facing mount at the body origin.
  static CameraModel fromFov(int width, int height, double hfov_rad, double max_range_m);
};

/// Optical frame of a forward-facing camera at p_B_C (body FLU), pitched down by pitch_down_rad.
Eigen::Isometry3d forwardCameraMount(const Eigen::Vector3d& p_B_C, double pitch_down_rad);

/// Body pose from position (frame W) and yaw about z (radians).
Eigen::Isometry3d bodyPose(const Eigen::Vector3d& p_W_B, double yaw_rad);

}  // namespace murmur::render
