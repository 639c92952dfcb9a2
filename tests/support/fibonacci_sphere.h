#pragma once

#include <cmath>

#include <Eigen/Core>

namespace murmur::testing {

/// Direction i of n evenly spread over the unit sphere (a Fibonacci sphere: z in equal steps,
/// the golden angle around it); deterministic, for fans of test beams.
inline Eigen::Vector3f fibonacciDirection(int i, int n) {
  const double z = 1.0 - 2.0 * (i + 0.5) / n;
  const double phi = i * 2.399963229728653;
  return {static_cast<float>(std::sqrt(1 - z * z) * std::cos(phi)), static_cast<float>(std::sqrt(1 - z * z) * std::sin(phi)),
          static_cast<float>(z)};
}

}  // namespace murmur::testing
