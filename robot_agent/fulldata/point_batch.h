#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "common/wire/map_wire.h"
#include "robot_agent/mapping/grid/beam_batch.h"

namespace murmur::fulldata {

/// The novel points of (part of) one frame, as baseline E2 shares them (idl/point_delta.idl
/// as a plain value): hits end on a surface, misses are no-return beams cut at max range; all
/// start at `origin_W`. Frame W, metres.
struct PointBatch {
  std::uint16_t robot = 0;        ///< sender
  std::uint16_t incarnation = 0;  ///< sender's incarnation
  std::uint32_t seq = 0;          ///< per sender, from 1
  std::uint64_t stamp_ns = 0;     ///< simulated time of the frame
  Eigen::Vector3f origin_W = Eigen::Vector3f::Zero();  ///< sensor origin
  std::vector<Eigen::Vector3f> hits_W;                 ///< novel in-range endpoints
  std::vector<Eigen::Vector3f> misses_W;               ///< novel no-return endpoints

  /// Number of points.
  std::size_t size() const { return hits_W.size() + misses_W.size(); }
  /// CDR payload of the message (encapsulation, header fields, origin, two sequences), bytes.
  std::size_t payloadBytes() const {
    constexpr std::size_t kPoint = wire::kPointBytes;  // the origin too is a Vec3f
    return 4 + 16 + kPoint + 4 + kPoint * hits_W.size() + 4 + kPoint * misses_W.size();
  }
};

/// The beams of a batch as one BeamBatch (storage owned here).
struct BatchBeams {
  std::vector<Eigen::Vector3f> ends_W;  ///< hits, then misses
  std::vector<std::uint8_t> in_range;   ///< 1 for hits, 0 for misses

  /// Fills from `batch`.
  void assign(const PointBatch& batch) {
    ends_W.assign(batch.hits_W.begin(), batch.hits_W.end());
    ends_W.insert(ends_W.end(), batch.misses_W.begin(), batch.misses_W.end());
    in_range.assign(batch.hits_W.size(), 1);
    in_range.resize(ends_W.size(), 0);
  }
  /// The view the grids integrate.
  mapping::BeamBatch view(const Eigen::Vector3f& origin_W) const { return {origin_W, ends_W, in_range}; }
};

/// Why a received batch was refused.
enum class PointReject {
  kBadSender,    ///< robot id 0, above the team size, or this robot's own id
  kTooLarge,     ///< more points than the configured bound
  kNonFinite,    ///< a NaN or infinite coordinate
  kOutOfBounds,  ///< the origin outside the mapped region (points beyond it are clipped)
  kTooLong,      ///< a point farther from the origin than the beam bound
  kCount,        ///< number of reasons
};

/// YAML/log spellings of PointReject.
constexpr std::array<std::pair<PointReject, const char*>, 5> enumNames(PointReject) {
  return {{{PointReject::kBadSender, "bad_sender"},
           {PointReject::kTooLarge, "too_large"},
           {PointReject::kNonFinite, "non_finite"},
           {PointReject::kOutOfBounds, "out_of_bounds"},
           {PointReject::kTooLong, "too_long"}}};
}

}  // namespace murmur::fulldata
