#pragma once

#include <cmath>
#include <cstddef>

#include <Eigen/Core>

namespace murmur::sensor {

/// The one pinhole depth camera model, conventions of idl/depth_frame.idl: optical frame C has
/// x right, y down, z forward; pixel (u, v) (u to the right, v downwards) looks along
/// ((u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy, 1) in C. Depth is z in C; returns with
/// z > max_range_m are "no return" (encoded 0). Plain value type.
struct PinholeCamera {
  int width = 0;             ///< pixels
  int height = 0;            ///< pixels
  double fx = 0.0;           ///< focal length, pixels
  double fy = 0.0;           ///< focal length, pixels
  double cx = 0.0;           ///< principal point, pixels (the image centre is width / 2)
  double cy = 0.0;           ///< principal point, pixels
  double max_range_m = 0.0;  ///< on depth z

  /// Square pixels and a centred principal point from the horizontal field of view.
  static PinholeCamera fromFov(int width, int height, double hfov_rad, double max_range_m) {
    const double f = 0.5 * width / std::tan(0.5 * hfov_rad);
    return PinholeCamera{width, height, f, f, 0.5 * width, 0.5 * height, max_range_m};
  }
  /// Ray of pixel (u, v) in C, scaled so that its z is 1.
  Eigen::Vector3d ray_C(int u, int v) const { return {(u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy, 1.0}; }
  /// Number of pixels.
  std::size_t pixelCount() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  /// Sizes in [1, 65535], finite positive focal lengths and range, finite principal point.
  bool valid() const {
    const auto finite_positive = [](double x) { return std::isfinite(x) && x > 0.0; };
    return width > 0 && height > 0 && width <= 65535 && height <= 65535 && finite_positive(fx) &&
           finite_positive(fy) && std::isfinite(cx) && std::isfinite(cy) && finite_positive(max_range_m);
  }
};

}  // namespace murmur::sensor
