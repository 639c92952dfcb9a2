#pragma once

#include <cstdint>
#include <vector>

#include "robot_agent/mapping/gaussian_component.h"

namespace murmur::sharing {

/// One robot's absolute contribution to a component's support (Sec. IV-B3, IV-C).
struct SupportChange {
  mapping::ComponentId id;
  float support = 0.0F;  ///< the contributor's own total for this component, not an increment
};

/// A map delta as plain values (decoded from / encoded to idl/map_delta.idl's MapDelta).
/// Normally everything in it is the sender's own: its components and its contributions. A
/// catch-up may carry the sender's components of an older incarnation (`owner_incarnation`),
/// and a return to a restarted robot carries that robot's own data as the sender holds it
/// (`owner` and `contributor` name the receiver; docs/sharing.md).
struct TeamDelta {
  std::uint16_t sender = 0;
  std::uint16_t incarnation = 0;        ///< the sender's current incarnation
  std::uint32_t seq = 0;                ///< per sender incarnation, +1 per delta
  std::uint64_t stamp_ns = 0;
  std::vector<mapping::GaussianComponent> added;  ///< components of (owner, owner_incarnation)
  std::vector<SupportChange> supports;            ///< the contributor's absolute contributions
  std::uint16_t owner = 0;              ///< robot of the ids in `added` (0 = the sender)
  std::uint16_t owner_incarnation = 0;  ///< incarnation of the ids in `added` (0 = `incarnation`)
  std::uint16_t contributor = 0;        ///< whose contributions `supports` are (0 = the sender)

  /// Robot of the ids in `added`.
  std::uint16_t ownerRobot() const { return owner == 0 ? sender : owner; }
  /// Incarnation of the ids in `added`.
  std::uint16_t ownerIncarnation() const { return owner_incarnation == 0 ? incarnation : owner_incarnation; }
  /// Whose contributions `supports` are.
  std::uint16_t contributorRobot() const { return contributor == 0 ? sender : contributor; }
};

}  // namespace murmur::sharing
