#pragma once

#include <cstdint>
#include <functional>

#include <Eigen/Core>

#include "common/geometry/splitmix64.h"
namespace murmur::mapping {

/// Globally unique component id: robot (16 bits) | incarnation (16 bits) | counter (32 bits).
/// An id is never reused: a restarted robot takes a new incarnation.
struct ComponentId {
  std::uint64_t value = 0;

  static constexpr ComponentId make(std::uint16_t robot, std::uint16_t incarnation, std::uint32_t counter) {
    return ComponentId{(std::uint64_t{robot} << 48) | (std::uint64_t{incarnation} << 32) | counter};
  }
  constexpr std::uint16_t robot() const { return static_cast<std::uint16_t>(value >> 48); }
  constexpr std::uint16_t incarnation() const { return static_cast<std::uint16_t>(value >> 32); }
  constexpr std::uint32_t counter() const { return static_cast<std::uint32_t>(value); }
  friend constexpr bool operator==(ComponentId a, ComponentId b) { return a.value == b.value; }
  friend constexpr bool operator<(ComponentId a, ComponentId b) { return a.value < b.value; }
};

/// One Gaussian of the global map (Sec. IV-A, IV-C): the six fields a robot shares.
/// Positions in metres in the world frame W.
struct GaussianComponent {
  ComponentId id;
  float support = 0.0F;                 ///< points modelled (fractional after updates, Sec. IV-B3)
  Eigen::Vector3f origin_W = Eigen::Vector3f::Zero();  ///< sensor origin of the frame it was fitted from
  Eigen::Vector3f mean_W = Eigen::Vector3f::Zero();
  Eigen::Matrix3f covariance = Eigen::Matrix3f::Identity();  ///< symmetric positive-definite, m^2
  bool in_range = true;                 ///< true: surface points; false: no-return (free-space) beams
};

/// Support a frame adds to one stored component (Sec. IV-B3): the robot's own evidence.
struct SupportIncrement {
  ComponentId id;
  float delta = 0.0F;
};

}  // namespace murmur::mapping

template <>
struct std::hash<murmur::mapping::ComponentId> {
  std::size_t operator()(murmur::mapping::ComponentId id) const noexcept {
    return static_cast<std::size_t>(murmur::geometry::mix64(id.value));  // ids are sequential: spread them
  }
};
