#pragma once

#include <cstdint>

#include "robot_agent/mapping/gaussian_component.h"

namespace murmur::sharing::testing {

/// A valid, flat surface component of `robot` (incarnation 1) with a distinct mean per counter.
inline mapping::GaussianComponent flatComponent(std::uint16_t robot, std::uint32_t counter, float support) {
  mapping::GaussianComponent c;
  c.id = mapping::ComponentId::make(robot, 1, counter);
  c.support = support;
  c.mean_W = Eigen::Vector3f(static_cast<float>(counter), static_cast<float>(robot), 1.0F);
  c.origin_W = Eigen::Vector3f(0.0F, static_cast<float>(robot), 1.0F);
  c.covariance = Eigen::Vector3f(0.04F, 0.02F, 0.001F).asDiagonal();
  return c;
}

}  // namespace murmur::sharing::testing
