#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "common/dds/pose_conversion.h"
#include "common/sensor/depth_image.h"
#include "idl/depth_frame.h"

namespace murmur::dds {

/// One received depth image with its true poses, owning its pixels (idl/depth_frame.idl
/// conventions); image() is the view every consumer reads.
struct SensorFrame {
  std::uint16_t robot = 0;
  std::uint32_t tick = 0;
  std::uint64_t stamp_ns = 0;
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
  sensor::PinholeCamera camera;  ///< as sent (single precision on the wire)
  std::vector<std::uint16_t> depth_mm;

  /// The image as the one depth image type (valid while this frame lives).
  sensor::DepthImage image() const { return {camera, depth_mm, T_W_C}; }
};

/// Takes a received frame apart (the depth buffer is moved, not copied); nullopt if its
/// poses are malformed: the frame is then treated as never received.
inline std::optional<SensorFrame> toSensorFrame(msg::DepthFrame&& m) {
  const std::optional<Eigen::Isometry3d> T_W_B = fromPose(m.T_W_B());
  const std::optional<Eigen::Isometry3d> T_W_C = fromPose(m.T_W_C());
  if (!T_W_B || !T_W_C) return std::nullopt;
  SensorFrame f;
  f.robot = m.robot();
  f.tick = m.tick();
  f.stamp_ns = m.stamp_ns();
  f.T_W_B = *T_W_B;
  f.T_W_C = *T_W_C;
  f.camera = sensor::PinholeCamera{m.width(), m.height(), m.fx(), m.fy(), m.cx(), m.cy(), m.max_range_m()};
  f.depth_mm = std::move(m.depth_mm());
  return f;
}

}  // namespace murmur::dds
