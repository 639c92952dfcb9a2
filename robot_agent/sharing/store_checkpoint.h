#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "robot_agent/mapping/gaussian_component.h"

namespace murmur::sharing {

/// One support contribution (component, contributing robot, absolute value).
struct Contribution {
  mapping::ComponentId id;
  std::uint16_t robot = 0;
  float value = 0.0F;
};

/// What a robot saves to recover after a crash: every component of its store (its own of
/// every incarnation and its teammates') and every ledger contribution, bit for bit.
struct Checkpoint {
  std::uint16_t robot = 0;
  std::uint16_t incarnation = 0;  ///< the incarnation that wrote it
  std::uint64_t stamp_ns = 0;     ///< simulated time of the last frame mapped
  std::vector<mapping::GaussianComponent> components;
  std::vector<Contribution> contributions;
};

/// Versioned binary form of a Checkpoint with a trailing FNV-1a 64 checksum (little-endian;
/// docs/sharing.md has the layout). Pure: bytes in, bytes out; the app writes the file.
class StoreCheckpoint {
 public:
  static constexpr std::uint32_t kVersion = 1;
  static constexpr std::size_t kComponentBytes = 61;
  static constexpr std::size_t kContributionBytes = 14;

  /// Outcome of decoding.
  enum class Status { kOk, kTruncated, kBadMagic, kBadVersion, kBadChecksum, kBadRecord };
  /// A decoded checkpoint, or the reason it is unusable (then `checkpoint` is empty).
  struct Decoded {
    Status status = Status::kOk;
    std::string message;  ///< words for the log when not kOk
    Checkpoint checkpoint;
  };

  /// Serialises `checkpoint`.
  static std::string encode(const Checkpoint& checkpoint);
  /// Parses bytes written by encode(); never throws, every defect is a status.
  static Decoded decode(std::string_view bytes);
};

/// Name of a decode status, for logs.
const char* toString(StoreCheckpoint::Status status);

}  // namespace murmur::sharing
