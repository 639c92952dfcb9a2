#pragma once

// Test helper: a small analytic scene (a room with axis-aligned boxes) ray cast into a depth
// image with the idl/depth_frame.idl conventions. Tests take a TestFrame, so a frame rendered by
// world_sim (e.g. in the AWS warehouse) can replace it later without touching the assertions.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "common/sensor/depth_image.h"

namespace murmur::mapping::testing {

/// Axis-aligned box in W, metres.
struct Aabb {
  Eigen::Vector3d lo;
  Eigen::Vector3d hi;
};

/// A closed room seen from inside, with solid boxes standing in it.
struct SyntheticScene {
  Aabb room{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 12, 6)};
  std::vector<Aabb> boxes{
      {Eigen::Vector3d(7, 2, 0), Eigen::Vector3d(9, 4.5, 2.5)},     // pallet stack, left
      {Eigen::Vector3d(10, 7, 0), Eigen::Vector3d(11.5, 9, 4)},     // shelf, right
      {Eigen::Vector3d(14, 4.5, 0), Eigen::Vector3d(15, 7.5, 1.2)}, // low crate ahead
      {Eigen::Vector3d(5, 8, 1.5), Eigen::Vector3d(6, 9, 2.5)},     // floating box (a mezzanine edge)
  };

  /// Ray parameter t of the first surface hit by o + t d (t > 0), +inf if none.
  double intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    double t_best = std::numeric_limits<double>::infinity();
    double t_exit = std::numeric_limits<double>::infinity();  // leaving the room through a wall
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 0) t_exit = std::min(t_exit, (room.hi[a] - o[a]) / d[a]);
      if (d[a] < 0) t_exit = std::min(t_exit, (room.lo[a] - o[a]) / d[a]);
    }
    if (t_exit > 0) t_best = t_exit;
    for (const Aabb& b : boxes) {
      double t0 = 0.0;
      double t1 = std::numeric_limits<double>::infinity();
      bool hit = true;
      for (int a = 0; a < 3 && hit; ++a) {
        if (d[a] == 0.0) {
          hit = o[a] >= b.lo[a] && o[a] <= b.hi[a];
          continue;
        }
        double ta = (b.lo[a] - o[a]) / d[a];
        double tb = (b.hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        hit = t0 <= t1;
      }
      if (hit && t0 > 0.0) t_best = std::min(t_best, t0);
    }
    return t_best;
  }
};

/// A depth frame with its own storage, intrinsics and pose.
struct TestFrame {
  int width = 0;
  int height = 0;
  float fx = 0, fy = 0, cx = 0, cy = 0;
  float max_range_m = 0;
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
  std::vector<std::uint16_t> depth_mm;

  /// The image over the storage seen from `seen_from` (valid while this frame lives).
  sensor::DepthImage view(const Eigen::Isometry3d& seen_from) const {
    return {{width, height, fx, fy, cx, cy, max_range_m}, depth_mm, seen_from};
  }
  /// The image seen from the frame's own pose.
  sensor::DepthImage view() const { return view(T_W_C); }
};

/// Camera optical frame at position_W looking horizontally along yaw (z_C forward, y_C down).
inline Eigen::Isometry3d cameraLookingAlong(const Eigen::Vector3d& position_W, double yaw_rad) {
  const Eigen::Vector3d z_C(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  const Eigen::Vector3d x_C(std::sin(yaw_rad), -std::cos(yaw_rad), 0.0);
  const Eigen::Vector3d y_C(0.0, 0.0, -1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x_C;
  T.linear().col(1) = y_C;
  T.linear().col(2) = z_C;
  T.translation() = position_W;
  return T;
}

/// Ray casts scene into a width x height pinhole image with horizontal field of view hfov_deg.
/// Returns beyond max_range_m along the ray encode as 0. Gaussian depth noise (metres, fixed seed).
inline TestFrame renderSyntheticFrame(const SyntheticScene& scene, int width, int height, double hfov_deg,
                                      float max_range_m, const Eigen::Isometry3d& T_W_C, double noise_m = 0.0,
                                      std::uint32_t seed = 1) {
  TestFrame f;
  f.width = width;
  f.height = height;
  f.fx = static_cast<float>(0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0));
  f.fy = f.fx;
  f.cx = 0.5F * static_cast<float>(width);
  f.cy = 0.5F * static_cast<float>(height);
  f.max_range_m = max_range_m;
  f.T_W_C = T_W_C;
  f.depth_mm.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m > 0 ? noise_m : 1.0);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d ray_C((u + 0.5 - f.cx) / f.fx, (v + 0.5 - f.cy) / f.fy, 1.0);
      const double t = scene.intersect(T_W_C.translation(), T_W_C.linear() * ray_C);  // t = z in C
      if (!std::isfinite(t) || t * ray_C.norm() > max_range_m) continue;
      const double z = t + (noise_m > 0 ? noise(rng) : 0.0);
      const long mm = std::lround(z * 1000.0);
      if (mm <= 0 || mm > 65535) continue;
      f.depth_mm[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)] =
          static_cast<std::uint16_t>(mm);
    }
  }
  return f;
}

/// The standard EM test frame: the synthetic room seen from near one end with 5 mm depth noise.
/// Swap this for a world_sim rendering (AWS warehouse) once that renderer exists.
inline TestFrame warehouseTestFrame(int width, int height, float max_range_m = 25.0F) {
  const Eigen::Isometry3d T_W_C = cameraLookingAlong(Eigen::Vector3d(2.0, 5.5, 1.6), 0.15);
  return renderSyntheticFrame(SyntheticScene{}, width, height, 90.0, max_range_m, T_W_C, 0.005, 7);
}

}  // namespace murmur::mapping::testing
