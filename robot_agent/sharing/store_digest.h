#pragma once

#include <cstdint>

#include "robot_agent/mapping/gaussian_component.h"

namespace murmur::sharing {

/// Order-independent digest of a set of components (ids, supports and parameters), published
/// in telemetry so that convergence can be checked from outside (issue: map digest). Two
/// stores hold the same map exactly when count and value agree. Adding then removing a
/// component restores the digest.
class StoreDigest {
 public:
  /// Adds a component with its current total support.
  void add(const mapping::GaussianComponent& component);
  /// Removes a component previously added with exactly these values.
  void remove(const mapping::GaussianComponent& component);
  std::uint64_t value() const { return sum_; }
  std::uint64_t count() const { return count_; }

  /// Hash of one component's id, support bits and parameter bits.
  static std::uint64_t hashOf(const mapping::GaussianComponent& component);

 private:
  std::uint64_t sum_ = 0;    ///< sum of hashes mod 2^64: commutative, invertible
  std::uint64_t count_ = 0;
};

}  // namespace murmur::sharing
