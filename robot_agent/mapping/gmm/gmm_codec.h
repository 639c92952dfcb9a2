#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "robot_agent/mapping/gaussian_component.h"

namespace murmur::mapping {

/// Binary GMM format, version 1 (all little-endian):
///   header 24 B: magic "MGMM", u16 version = 1, u16 record size = 61, u64 count,
///                u32 CRC-32 (IEEE) of the records, u32 reserved = 0;
///   count records of 61 B: u64 id, f32 support, f32 origin[3], f32 mean[3],
///                f32 covariance upper triangle [xx xy xz yy yz zz], u8 in_range (0/1).
namespace gmm_codec {

inline constexpr std::uint16_t kVersion = 1;        ///< current format version
inline constexpr std::size_t kHeaderBytes = 24;     ///< header size
inline constexpr std::size_t kRecordBytes = 61;     ///< bytes per component

/// Why a buffer was rejected.
enum class DecodeStatus {
  kOk,
  kTruncated,           ///< shorter than its header says
  kBadMagic,            ///< not a murmur GMM buffer
  kUnsupportedVersion,  ///< written by a newer format
  kBadRecordSize,       ///< record size does not match the version
  kTrailingBytes,       ///< longer than its header says
  kChecksumMismatch,    ///< records corrupted
  kInvalidComponent,    ///< a record is not finite, has negative support or a non-SPD covariance
};

/// Decoded components, or the reason and a message naming the offending byte/record.
struct DecodeResult {
  DecodeStatus status = DecodeStatus::kOk;
  std::string message;                       ///< empty on success
  std::vector<GaussianComponent> components;  ///< in file order; empty on failure
  /// True on success.
  bool ok() const { return status == DecodeStatus::kOk; }
};

/// Encodes `components` in order (exact: floats are stored bit for bit).
std::vector<std::uint8_t> encode(std::span<const GaussianComponent> components);
/// Decodes and checks a buffer; never throws, never reads out of bounds.
DecodeResult decode(std::span<const std::uint8_t> bytes);
/// Encoded size of `count` components, bytes.
constexpr std::size_t encodedBytes(std::size_t count) { return kHeaderBytes + count * kRecordBytes; }
/// CRC-32 (IEEE 802.3, reflected, as zlib) of `bytes`.
std::uint32_t crc32(std::span<const std::uint8_t> bytes);

/// Binary little-endian PLY of the components for viewers: per vertex x y z (mean), support,
/// in_range, sensor origin ox oy oz, and the 1-sigma ellipsoid semi-axes a0 a1 a2 (x y z each,
/// eigenvectors scaled by the square roots of the eigenvalues, largest first).
std::vector<std::uint8_t> encodePly(std::span<const GaussianComponent> components);

}  // namespace gmm_codec
}  // namespace murmur::mapping
