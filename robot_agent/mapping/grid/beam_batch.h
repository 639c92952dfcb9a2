#pragma once

#include <cstdint>
#include <span>

#include <Eigen/Core>

namespace murmur::mapping {

/// A frame's beams as plain views (no ownership): all share one sensor origin.
/// Endpoints flagged in range end in a surface (free along the beam, occupied at the end);
/// the others are no-return beams cut at max range (free only). Frame W, metres.
struct BeamBatch {
  BeamBatch() = default;
  BeamBatch(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> ends, std::span<const std::uint8_t> returns,
            std::span<const std::uint8_t> protecting = {})
      : origin_W(origin), ends_W(ends), in_range(returns), protects(protecting) {}

  Eigen::Vector3f origin_W = Eigen::Vector3f::Zero();  ///< sensor origin of every beam
  std::span<const Eigen::Vector3f> ends_W;              ///< beam endpoints
  std::span<const std::uint8_t> in_range;               ///< 1 = surface return, 0 = no return; size of ends_W
  /// Per beam, 1 if its return takes precedence over the batch's misses (hits first); empty:
  /// every return does (a sensor frame).
  std::span<const std::uint8_t> protects;

  /// Number of beams.
  std::size_t size() const { return ends_W.size(); }
};

}  // namespace murmur::mapping
