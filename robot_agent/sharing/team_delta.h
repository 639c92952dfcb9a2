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
struct TeamDelta {
  std::uint16_t sender = 0;
  std::uint16_t incarnation = 0;
  std::uint32_t seq = 0;
  std::uint64_t stamp_ns = 0;
  std::vector<mapping::GaussianComponent> added;  ///< the sender's new components
  std::vector<SupportChange> supports;            ///< the sender's contributions
};

}  // namespace murmur::sharing
