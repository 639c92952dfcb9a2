#pragma once

#include <cstdint>

namespace murmur::robot_agent {

/// The seed of every MC ray trace a robot runs (its frames, teammates' components, support
/// raises): one seed for every frame, so that a refilled slab equals a fresh rebuild (Fig. 3).
/// Tools that refill a saved map as the robot did use it too (tests/support/map_safety.h).
inline constexpr std::uint64_t kMcSeed = 0x6d75726d7572ULL;

}  // namespace murmur::robot_agent
