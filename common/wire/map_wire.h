#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace murmur::wire {

// The one place that knows the map's wire format (idl/map_delta.idl, CDR as Fast DDS writes
// it): the sizes every byte estimate uses and the half-precision floats of the covariance.
// tests/idl checks the sizes against serialized messages.

/// One GmmComponent of a MapDelta: counter u32, support f32, mean_mm 3 x i16, chol_f16 6 x u16,
/// origin index u8, flags u8.
inline constexpr int kComponentBytes = 28;
/// One SupportUpdate: counter u32, support f32.
inline constexpr int kSupportBytes = 8;
/// One sensor origin of a MapDelta (Vec3f).
inline constexpr int kOriginBytes = 12;
/// The header of one SupportBatch: owner robot and incarnation (2 x u16) and its length (u32).
inline constexpr int kBatchHeaderBytes = 8;
/// One point of a point stream (Vec3f): PointDelta's points, and the novel-point counterfactual.
inline constexpr int kPointBytes = 12;

/// IEEE 754 half bits of `value` (round to nearest even; overflow gives infinity).
inline std::uint16_t encodeHalf(float value) { return Eigen::numext::bit_cast<std::uint16_t>(Eigen::half(value)); }
/// Float value of IEEE 754 half bits (exact; subnormals, infinities and NaN included).
inline float decodeHalf(std::uint16_t bits) {
  return static_cast<float>(Eigen::half(Eigen::half_impl::raw_uint16_to_half(bits)));
}

}  // namespace murmur::wire
