#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "common/dds/pose_conversion.h"
#include "idl/depth_frame.h"

namespace murmur::dds {

/// One depth image with its true poses, as plain values (idl/depth_frame.idl conventions).
struct SensorFrame {
  std::uint16_t robot = 0;
  std::uint32_t tick = 0;
  std::uint64_t stamp_ns = 0;
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
  float fx = 0.0F, fy = 0.0F, cx = 0.0F, cy = 0.0F, max_range_m = 0.0F;
  int width = 0, height = 0;
  std::vector<std::uint16_t> depth_mm;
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
  f.fx = m.fx();
  f.fy = m.fy();
  f.cx = m.cx();
  f.cy = m.cy();
  f.max_range_m = m.max_range_m();
  f.width = m.width();
  f.height = m.height();
  f.depth_mm = std::move(m.depth_mm());
  return f;
}

}  // namespace murmur::dds
