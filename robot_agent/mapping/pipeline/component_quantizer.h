#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "robot_agent/mapping/gaussian_component.h"

namespace murmur::mapping {

/// One component at the wire precision of idl/map_delta.idl (GmmComponent without the origin
/// index): what the DDS codec copies field by field. Plain data.
struct WireComponent {
  std::uint32_t counter = 0;                 ///< id counter; robot and incarnation travel in the delta header
  float support = 0.0F;                      ///< points modelled, kept as float
  std::array<std::int16_t, 3> mean_mm{};     ///< mean minus sensor origin, millimetres, frame W
  std::array<std::uint16_t, 6> chol_f16{};   ///< lower Cholesky factor L00 L10 L11 L20 L21 L22, metres, IEEE half bits
  bool in_range = true;                      ///< flags bit 0
};

/// Pure encode/decode of the wire fields (idl/map_delta.idl) and snapping of components to that
/// precision, so that every robot holds bit-identical components. Invariant, for any c that
/// snap accepts: fromWire(*toWire(*snap(c), o), o, id) == *snap(c) bit for bit (o = c.origin_W,
/// world coordinates within +-1 km so that float keeps sub-0.1 mm steps).
namespace component_quantizer {

/// Mean minus origin in whole millimetres (rounded to nearest); nullopt if not finite or beyond +-32.767 m.
std::optional<std::array<std::int16_t, 3>> encodeMeanMm(const Eigen::Vector3f& mean_W, const Eigen::Vector3f& origin_W);
/// origin_W + mm / 1000, evaluated in float in a fixed order (the one decoding every robot uses).
Eigen::Vector3f decodeMeanMm(const std::array<std::int16_t, 3>& mean_mm, const Eigen::Vector3f& origin_W);

/// Lower Cholesky factor of `covariance` in half bits; nullopt if not finite, not symmetric
/// positive-definite, or if the rounded factor does not give a positive-definite float matrix.
/// When `covariance` is already a decoded factor (a snapped component), returns that factor.
std::optional<std::array<std::uint16_t, 6>> encodeCholesky(const Eigen::Matrix3f& covariance);
/// L L^T of the half factor, computed in double and rounded once to float (exactly symmetric).
/// nullopt if the bits are not finite or the result is not positive-definite in float.
std::optional<Eigen::Matrix3f> decodeCholesky(const std::array<std::uint16_t, 6>& chol_f16);

/// The wire form of `component` relative to `origin_W`; nullopt if it cannot be represented
/// (non-finite, negative support, offset beyond 32.767 m, not positive-definite after rounding).
std::optional<WireComponent> toWire(const GaussianComponent& component, const Eigen::Vector3f& origin_W);
/// The component a wire record stands for, with the full `id` (from the delta header and the
/// counter); nullopt for records that are not finite, have negative support or a singular factor.
std::optional<GaussianComponent> fromWire(const WireComponent& wire, const Eigen::Vector3f& origin_W, ComponentId id);

/// `component` snapped to wire precision relative to its own sensor origin (id kept), or
/// nullopt when it is not representable (the caller drops it and counts it).
std::optional<GaussianComponent> snap(const GaussianComponent& component);

}  // namespace component_quantizer
}  // namespace murmur::mapping
