#pragma once

#include <cstdint>
#include <span>

#include <Eigen/Geometry>

#include "common/sensor/pinhole_camera.h"

namespace murmur::sensor {

/// The one depth image type: a non-owning view of a row-major image (camera.width *
/// camera.height entries, millimetres of depth z in C, 0 = no return) with its camera and the
/// optical frame's pose in W (idl/depth_frame.idl). What a consumer makes of a no-return beam
/// (free to max_range_m along the ray or on z) is the consumer's.
struct DepthImage {
  PinholeCamera camera;
  std::span<const std::uint16_t> depth_mm;
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();

  /// A valid camera, one depth per pixel and a finite pose.
  bool valid() const {
    return camera.valid() && depth_mm.size() == camera.pixelCount() && T_W_C.matrix().allFinite();
  }
  /// Depth of pixel (u, v), millimetres.
  std::uint16_t at(int u, int v) const {
    return depth_mm[static_cast<std::size_t>(v) * static_cast<std::size_t>(camera.width) + static_cast<std::size_t>(u)];
  }
};

}  // namespace murmur::sensor
