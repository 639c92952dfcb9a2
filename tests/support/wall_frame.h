#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/sensor/depth_image.h"

namespace murmur::testing {

/// A 64 x 48 pinhole depth frame (90 degrees horizontally) from `position_W` looking along +x
/// (optical z = world x, optical x = world -y, optical y = world -z), every pixel seeing a wall
/// at x = wall_x_m (depth is z in C, i.e. the distance along x), or nothing (0) without a wall.
/// The image views `depth`: keep the object alive while the image is used.
struct WallFrame {
  std::vector<std::uint16_t> depth;
  sensor::DepthImage image;

  WallFrame(const Eigen::Vector3d& position_W, double wall_x_m, bool wall = true) {
    image.camera = sensor::PinholeCamera{64, 48, 32.0, 32.0, 32.0, 24.0, 10.0};
    const auto mm = static_cast<std::uint16_t>(std::lround(1000.0 * (wall_x_m - position_W.x())));
    depth.assign(image.camera.pixelCount(), wall ? mm : std::uint16_t{0});
    image.depth_mm = depth;
    Eigen::Matrix3d R_W_C;
    R_W_C.col(0) = Eigen::Vector3d(0, -1, 0);
    R_W_C.col(1) = Eigen::Vector3d(0, 0, -1);
    R_W_C.col(2) = Eigen::Vector3d(1, 0, 0);
    image.T_W_C.linear() = R_W_C;
    image.T_W_C.translation() = position_W;
  }
  WallFrame(const WallFrame&) = delete;
  WallFrame& operator=(const WallFrame&) = delete;
};

}  // namespace murmur::testing
