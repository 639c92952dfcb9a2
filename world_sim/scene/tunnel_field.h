#pragma once

#include <cstdint>

#include "world_sim/scene/procedural_tunnels.h"
#include "world_sim/scene/world.h"

namespace murmur::scene {

/// How a tunnel network's air is turned into triangles.
struct TunnelCarving {
  std::uint64_t seed = 1;               ///< of the roughness noise
  double roughness_m = 0.15;            ///< amplitude of the wall and ceiling noise
  double roughness_wavelength_m = 2.0;  ///< lattice pitch of the value noise
  double cell_m = 0.5;                  ///< distance-field sampling
};

/// The skin of the network's air, facing into it: a signed distance field (negative in the air)
/// of rounded-rectangle tunnels along their floors, round shafts at the nodes and rounded boxes
/// for the chambers, their union sampled every cell_m and extracted with surface nets. Walls and
/// ceilings move by value noise of amplitude roughness_m; floors stay flat across. Tunnels with
/// open_ceiling lose the faces above the flat span of their ceiling (walls stay whole). One
/// model per segment ("procedural:tunnel"), node ("procedural:junction") and chamber
/// ("procedural:chamber"), owning the faces whose air sample is closest to it. No start region.
World carveTunnels(const TunnelNetwork& network, const TunnelCarving& carving);

}  // namespace murmur::scene
