#include "robot_agent/mapping/frame/depth_to_points.h"

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace murmur::mapping {
namespace {

bool finitePositive(float x) { return std::isfinite(x) && x > 0.0F; }

bool frameIsValid(const DepthFrameView& f) {
  if (f.width <= 0 || f.height <= 0 || f.width > 65535 || f.height > 65535) return false;
  if (f.depth_mm.size() != static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height)) return false;
  return finitePositive(f.fx) && finitePositive(f.fy) && std::isfinite(f.cx) && std::isfinite(f.cy) &&
         finitePositive(f.max_range_m);
}

}  // namespace

DepthToPoints::Status DepthToPoints::convert(const DepthFrameView& frame, const Eigen::Isometry3f& T_W_C,
                                             PointCloud& cloud) const {
  cloud.clear();
  cloud.width = frame.width;
  cloud.height = frame.height;
  cloud.origin_W = T_W_C.translation();
  if (!frameIsValid(frame) || !T_W_C.matrix().allFinite()) return Status::kBadFrame;

  const int stride = config_.pixel_stride;
  const std::size_t expected = static_cast<std::size_t>((frame.width + stride - 1) / stride) *
                               static_cast<std::size_t>((frame.height + stride - 1) / stride);
  cloud.points_W.reserve(expected);
  cloud.pixels.reserve(expected);
  cloud.in_range.reserve(expected);

  const Eigen::Matrix3f R_W_C = T_W_C.linear();
  const Eigen::Vector3f t_W = T_W_C.translation();
  const float min_depth_mm = config_.min_depth_m * 1000.0F;
  for (int v = 0; v < frame.height; v += stride) {
    const float ray_y = (static_cast<float>(v) + 0.5F - frame.cy) / frame.fy;
    const std::size_t row = static_cast<std::size_t>(v) * static_cast<std::size_t>(frame.width);
    for (int u = 0; u < frame.width; u += stride) {
      const float ray_x = (static_cast<float>(u) + 0.5F - frame.cx) / frame.fx;
      const std::uint16_t d_mm = frame.depth_mm[row + static_cast<std::size_t>(u)];
      const Eigen::Vector3f ray_C(ray_x, ray_y, 1.0F);  // z = 1: depth is the ray parameter
      float z_m = 0.0F;
      std::uint8_t flag = 1;
      if (d_mm == 0) {
        if (!config_.keep_no_return) continue;
        z_m = frame.max_range_m / ray_C.norm();  // end of the beam at max range along the ray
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
