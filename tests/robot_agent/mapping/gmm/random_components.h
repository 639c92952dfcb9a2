#pragma once

#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "robot_agent/mapping/gaussian_component.h"

namespace murmur::mapping::test {

/// Random valid components: means in a cube of half-edge `extent_m`, random orientations,
/// standard deviations 0.01..max_sd_m, sensor origin within 2.5 m per axis of the mean.
inline std::vector<GaussianComponent> randomComponents(int n, float extent_m, std::uint32_t seed,
                                                       float max_sd_m = 0.6F) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  std::uniform_real_distribution<float> sd(0.01F, max_sd_m);
  std::vector<GaussianComponent> out;
  for (int i = 0; i < n; ++i) {
    GaussianComponent c;
    c.id = ComponentId::make(static_cast<std::uint16_t>(i % 3), 1, static_cast<std::uint32_t>(i));
    c.support = 10.0F + 200.0F * (u(rng) + 1.0F);
    c.mean_W = extent_m * Eigen::Vector3f(u(rng), u(rng), u(rng));
    c.origin_W = c.mean_W + 2.5F * Eigen::Vector3f(u(rng), u(rng), u(rng));
    const Eigen::Matrix3f R = Eigen::Quaternionf(Eigen::Vector4f(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    const Eigen::Vector3f s(sd(rng), sd(rng), sd(rng));
    c.covariance = R * s.cwiseAbs2().asDiagonal() * R.transpose();
    c.covariance = 0.5F * (c.covariance + c.covariance.transpose()).eval();
    c.in_range = u(rng) > -0.5F;
    out.push_back(c);
  }
  return out;
}

}  // namespace murmur::mapping::test
