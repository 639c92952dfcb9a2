#pragma once

#include <optional>
#include <string>

#include "idl/map_delta.h"
#include "robot_agent/sharing/team_delta.h"

namespace murmur::robot_agent {

/// A decoded MapDelta: the plain delta plus what could not be decoded (counted as rejects).
struct DecodedDelta {
  sharing::TeamDelta delta;
  std::uint32_t undecodable = 0;  ///< components with a bad origin index, non-finite or singular fields
  std::string first_problem;
};

/// Converts between sharing::TeamDelta and the compact wire form of idl/map_delta.idl
/// (components of common/wire's sizes relative to shared sensor origins, supports grouped by owner).
class MapDeltaCodec {
 public:
  /// Encodes a delta. Components must already be snapped to wire precision (the pipeline does
  /// it) and come from at most 255 distinct sensor origins; nullopt otherwise.
  static std::optional<msg::MapDelta> encode(const sharing::TeamDelta& delta);
  /// Decodes what a teammate sent; never throws, bad records are skipped and counted.
  static DecodedDelta decode(const msg::MapDelta& message);
};

}  // namespace murmur::robot_agent
