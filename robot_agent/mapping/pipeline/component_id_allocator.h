#pragma once

#include <cassert>
#include <cstdint>
#include <limits>

#include "robot_agent/mapping/gaussian_component.h"

namespace murmur::mapping {

/// Hands out this robot's component ids (robot, incarnation, counter) with the counter rising
/// from 1 (0 is never a valid counter). A restarted robot must take a new incarnation, so ids
/// are never reused. Not thread-safe.
class ComponentIdAllocator {
 public:
  /// Ids of `robot` in `incarnation`, the first one with counter `first_counter` (>= 1).
  ComponentIdAllocator(std::uint16_t robot, std::uint16_t incarnation, std::uint32_t first_counter = 1)
      : robot_(robot), incarnation_(incarnation), next_(first_counter) {
    assert(first_counter >= 1);
  }

  /// A fresh id. Asserts that the 32-bit counter is not exhausted.
  ComponentId next() {
    assert(next_ != 0 && "component id counter exhausted");
    const ComponentId id = ComponentId::make(robot_, incarnation_, next_);
    next_ = next_ == std::numeric_limits<std::uint32_t>::max() ? 0 : next_ + 1;
    return id;
  }
  /// Counter the next id will carry (0 once exhausted).
  std::uint32_t nextCounter() const { return next_; }
  /// Number of ids handed out so far by this allocator (assuming it started at 1).
  std::uint32_t issued() const { return next_ == 0 ? std::numeric_limits<std::uint32_t>::max() : next_ - 1; }
  /// Robot field of every id.
  std::uint16_t robot() const { return robot_; }
  /// Incarnation field of every id.
  std::uint16_t incarnation() const { return incarnation_; }

 private:
  std::uint16_t robot_;
  std::uint16_t incarnation_;
  std::uint32_t next_;
};

}  // namespace murmur::mapping
