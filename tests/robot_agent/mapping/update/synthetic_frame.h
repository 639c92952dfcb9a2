#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "robot_agent/mapping/gaussian_component.h"
#include "robot_agent/mapping/grid/beam_batch.h"

namespace murmur::mapping::test {

/// A closed room [min, max] with one box pillar inside, ray cast analytically. Its planes lie
/// mid-cell for a 0.1 m grid: a surface on a cell boundary splits its points between two
/// cells by rounding alone, which no sampled model can reproduce.
struct Room {
  Eigen::Vector3f min_W{-3.95F, -2.95F, -0.05F};
  Eigen::Vector3f max_W{4.05F, 3.05F, 3.05F};
  Eigen::Vector3f pillar_min_W{1.55F, -0.45F, -0.05F};
  Eigen::Vector3f pillar_max_W{2.05F, 0.55F, 3.05F};

  /// Distance to the first surface along unit `d` from `o` inside the room.
  float cast(const Eigen::Vector3f& o, const Eigen::Vector3f& d) const {
    float t = std::numeric_limits<float>::infinity();
    for (int i = 0; i < 3; ++i) {
      if (d[i] > 0.0F) t = std::min(t, (max_W[i] - o[i]) / d[i]);
      if (d[i] < 0.0F) t = std::min(t, (min_W[i] - o[i]) / d[i]);
    }
    float t0 = 0.0F;
    float t1 = t;
    for (int i = 0; i < 3 && t0 <= t1; ++i) {
      if (d[i] == 0.0F) {
        if (o[i] < pillar_min_W[i] || o[i] > pillar_max_W[i]) t1 = -1.0F;
        continue;
      }
      float a = (pillar_min_W[i] - o[i]) / d[i];
      float b = (pillar_max_W[i] - o[i]) / d[i];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    return t0 <= t1 ? std::min(t, t0) : t;
  }
};

/// One depth frame as points: pinhole camera at `origin_W` looking along yaw, 90 deg horizontal
/// field of view, `width` x `height` pixels, beams cut at `max_range_m` (no return).
struct Frame {
  Eigen::Vector3f origin_W;
  std::vector<Eigen::Vector3f> ends_W;
  std::vector<std::uint8_t> in_range;
  int width = 0;
  int height = 0;

  BeamBatch batch() const { return BeamBatch{origin_W, ends_W, in_range}; }
};

inline Frame renderFrame(const Room& room, const Eigen::Vector3f& origin_W, float yaw_rad, int width = 160,
                         int height = 120, float max_range_m = 5.0F) {
  Frame f;
  f.origin_W = origin_W;
  f.width = width;
  f.height = height;
  const float fx = 0.5F * static_cast<float>(width);  // tan(45 deg) = 1
  const Eigen::Matrix3f R = Eigen::AngleAxisf(yaw_rad, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3f d_C(1.0F, -(static_cast<float>(u) + 0.5F - 0.5F * static_cast<float>(width)) / fx,
                                -(static_cast<float>(v) + 0.5F - 0.5F * static_cast<float>(height)) / fx);
      const Eigen::Vector3f d_W = (R * d_C).normalized();
      const float t = room.cast(origin_W, d_W);
      const bool hit = t <= max_range_m;
      f.ends_W.push_back(origin_W + (hit ? t : max_range_m) * d_W);
      f.in_range.push_back(hit ? 1 : 0);
    }
  }
  return f;
}

/// Stand-in for EM in tests: one Gaussian per image tile of `tile` x `tile` pixels and per
/// kind (in range / no return), moments of its points, eigenvalues floored at `floor_m2`.
inline std::vector<GaussianComponent> tileComponents(const Frame& f, int tile, std::uint16_t robot,
                                                     std::uint32_t& counter, float floor_m2 = 1e-4F) {
  std::vector<GaussianComponent> out;
  for (int v0 = 0; v0 < f.height; v0 += tile) {
    for (int u0 = 0; u0 < f.width; u0 += tile) {
      for (int kind = 1; kind >= 0; --kind) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        Eigen::Matrix3d sq = Eigen::Matrix3d::Zero();
        int n = 0;
        for (int v = v0; v < std::min(v0 + tile, f.height); ++v)
          for (int u = u0; u < std::min(u0 + tile, f.width); ++u) {
            const std::size_t i = static_cast<std::size_t>(v * f.width + u);
            if (f.in_range[i] != kind) continue;
            const Eigen::Vector3d p = f.ends_W[i].cast<double>();
            sum += p;
            sq += p * p.transpose();
            ++n;
          }
        if (n == 0) continue;
        const Eigen::Vector3d mean = sum / n;
        Eigen::Matrix3d cov = sq / n - mean * mean.transpose();
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (cov + cov.transpose()));
        const Eigen::Vector3d ev = eig.eigenvalues().cwiseMax(static_cast<double>(floor_m2));
        cov = eig.eigenvectors() * ev.asDiagonal() * eig.eigenvectors().transpose();
        GaussianComponent c;
        c.id = ComponentId::make(robot, 1, counter++);
        c.support = static_cast<float>(n);
        c.origin_W = f.origin_W;
        c.mean_W = mean.cast<float>();
        c.covariance = (0.5 * (cov + cov.transpose())).cast<float>();
        c.in_range = kind == 1;
        out.push_back(c);
      }
    }
  }
  return out;
}

}  // namespace murmur::mapping::test
