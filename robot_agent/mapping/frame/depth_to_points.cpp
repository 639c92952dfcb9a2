#include "robot_agent/mapping/frame/depth_to_points.h"

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace murmur::mapping {

DepthToPoints::Status DepthToPoints::convert(const sensor::DepthImage& image, PointCloud& cloud) const {
  const sensor::PinholeCamera& camera = image.camera;
  const Eigen::Isometry3f T_W_C(image.T_W_C.cast<float>());
  cloud.clear();
  cloud.width = camera.width;
  cloud.height = camera.height;
  cloud.origin_W = T_W_C.translation();
  if (!image.valid() || !T_W_C.matrix().allFinite()) return Status::kBadFrame;
  const auto fx = static_cast<float>(camera.fx);
  const auto fy = static_cast<float>(camera.fy);
  const auto cx = static_cast<float>(camera.cx);
  const auto cy = static_cast<float>(camera.cy);
  const auto max_range_m = static_cast<float>(camera.max_range_m);

  const int stride = config_.pixel_stride;
  const std::size_t expected = static_cast<std::size_t>((camera.width + stride - 1) / stride) *
                               static_cast<std::size_t>((camera.height + stride - 1) / stride);
  cloud.points_W.reserve(expected);
  cloud.pixels.reserve(expected);
  cloud.in_range.reserve(expected);

  const Eigen::Matrix3f R_W_C = T_W_C.linear();
  const Eigen::Vector3f t_W = T_W_C.translation();
  const float min_depth_mm = config_.min_depth_m * 1000.0F;
  for (int v = 0; v < camera.height; v += stride) {
    const float ray_y = (static_cast<float>(v) + 0.5F - cy) / fy;
    const std::size_t row = static_cast<std::size_t>(v) * static_cast<std::size_t>(camera.width);
    for (int u = 0; u < camera.width; u += stride) {
      const float ray_x = (static_cast<float>(u) + 0.5F - cx) / fx;
      const std::uint16_t d_mm = image.depth_mm[row + static_cast<std::size_t>(u)];
      const Eigen::Vector3f ray_C(ray_x, ray_y, 1.0F);  // z = 1: depth is the ray parameter
      float z_m = 0.0F;
      std::uint8_t flag = 1;
      if (d_mm == 0) {
        if (!config_.keep_no_return) continue;
        z_m = max_range_m / ray_C.norm();  // end of the beam at max range along the ray
        flag = 0;
      } else {
        if (static_cast<float>(d_mm) < min_depth_mm) continue;
        z_m = static_cast<float>(d_mm) * 0.001F;
      }
      cloud.points_W.push_back(R_W_C * (z_m * ray_C) + t_W);
      cloud.pixels.push_back(PixelIndex{static_cast<std::uint16_t>(u), static_cast<std::uint16_t>(v)});
      cloud.in_range.push_back(flag);
    }
  }
  return Status::kOk;
}

}  // namespace murmur::mapping
