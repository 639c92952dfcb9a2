#pragma once

#include <Eigen/Geometry>

#include "world_sim/scene/procedural_office.h"
#include "common/geometry/splitmix64.h"
#include "world_sim/scene/triangle_mesh.h"

namespace murmur::scene {

/// How densely rooms are furnished and how much floor the furniture must leave free.
struct FurnitureRules {
  double items_per_m2 = 0.25;  ///< items tried per m^2 of room floor
  double body_radius_m = 0.35;  ///< every door stays reachable for a disc of this radius
};

/// Desks with chairs, cabinets, shelves, box stacks against the walls of plan.rooms[room] and
/// perhaps a table in its middle (frame W). Each item is kept only if the floor stays connected:
/// on a 0.1 m grid of the room, the cells at least body_radius_m from the walls and from every
/// item's footprint join all the room's doors and hold at least 60 % of the empty room's such
/// cells. Nothing stands in the 1 m in front of a door.
TriangleMesh furnishRoom(const OfficePlan& plan, int room, const FurnitureRules& rules, geometry::SplitMix64& rng);

/// A reception counter, sofas and plants along the hall's -x wall (within 1 m of it).
TriangleMesh furnishHall(const Eigen::AlignedBox2d& hall_W, geometry::SplitMix64& rng);

}  // namespace murmur::scene
