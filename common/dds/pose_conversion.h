#pragma once

#include <optional>

#include <Eigen/Geometry>

#include "idl/geometry.h"

namespace murmur::dds {

/// msg::Pose (idl/geometry.idl) from a rigid transform T_W_X.
inline msg::Pose toPose(const Eigen::Isometry3d& T) {
  msg::Pose p;
  p.position_m().x(static_cast<float>(T.translation().x()));
  p.position_m().y(static_cast<float>(T.translation().y()));
  p.position_m().z(static_cast<float>(T.translation().z()));
  const Eigen::Quaterniond q(T.linear());
  p.qw(static_cast<float>(q.w()));
  p.qx(static_cast<float>(q.x()));
  p.qy(static_cast<float>(q.y()));
  p.qz(static_cast<float>(q.z()));
  return p;
}

/// The transform of a received pose; nullopt if it is not finite or its quaternion is
/// (near) zero. The quaternion is normalised.
inline std::optional<Eigen::Isometry3d> fromPose(const msg::Pose& p) {
  const Eigen::Quaterniond q(p.qw(), p.qx(), p.qy(), p.qz());
  const Eigen::Vector3d t(p.position_m().x(), p.position_m().y(), p.position_m().z());
  if (!t.allFinite() || !q.coeffs().allFinite() || q.norm() < 1e-6) return std::nullopt;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

}  // namespace murmur::dds
