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
/// of rounded-rectangle tunnels along their floors, round shafts at the nodes, rounded boxes for
/// the chambers and for the stopes over open ceilings (the tunnel's walls carried up to the cap,
/// so the tunnel has no ceiling there), their union sampled every cell_m and extracted with
/// surface nets. Walls and ceilings move by value noise of amplitude roughness_m; floors stay flat
/// across. The skin is closed. One model per segment ("procedural:tunnel"), node
/// ("procedural:junction"), chamber ("procedural:chamber") and stope ("procedural:stope", named
/// after its tunnel), owning the faces whose air sample is closest to it. No start region.
World carveTunnels(const TunnelNetwork& network, const TunnelCarving& carving);

}  // namespace murmur::scene
