#pragma once

#include <span>

#include <Eigen/Core>

#include "robot_agent/mapping/gaussian_component.h"

namespace murmur::mapping {

/// Exact mean log-likelihood (nats per point) of points under the mixture whose weights are the
/// components' supports normalised to sum 1; every component is evaluated for every point (slow,
/// for tests, benchmarks and offline checks). Non-finite points are skipped. Empty: -infinity.
double meanLogLikelihood(std::span<const Eigen::Vector3f> points_W, std::span<const GaussianComponent> components);

}  // namespace murmur::mapping
