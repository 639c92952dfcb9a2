#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "robot_agent/app/mc_seed.h"
#include "robot_agent/mapping/gmm/gmm_store.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"
#include "robot_agent/mapping/update/mc_ray_tracer.h"
#include "robot_agent/planning/safe_set.h"
#include "world_sim/motion/collision_checker.h"

namespace murmur::testing {

/// How a saved map looks to the planner, against the world's true geometry (the map_safety
/// tool): a local grid is refilled from the store by MC ray tracing, fenced and turned into the
/// planner's safe set, and each cell is checked against the mesh.
struct MapSafetyConfig {
  mapping::OccupancyGrid::Config grid;
  mapping::McRayTracer::Config mc;
  planning::SafeSet::Config safe;
  /// The planner's geofence (cells whose centre is outside are obstacles); min > max: none.
  Eigen::Vector3d fence_min_m{1.0, 1.0, 1.0};
  Eigen::Vector3d fence_max_m{-1.0, -1.0, -1.0};
  std::uint64_t seed = robot_agent::kMcSeed;  ///< the robot's MC seed

  bool hasFence() const { return (fence_min_m.array() <= fence_max_m.array()).all(); }
  /// Cells nearer a face of their box than this are not counted: the safe set cannot see
  /// obstacles beyond the face (the collision radius plus a cell).
  double marginM() const { return safe.collision_radius_m + grid.resolution_m; }
};

/// One colliding safe cell: where, what the grid held, and the two clearances.
struct CollidingCell {
  Eigen::Vector3d centre_W;
  float p = 0.0F;
  double believed_clearance_m = 0.0;
  double true_clearance_m = 0.0;
};

/// Counts over the counted cells of one box (inside the fence and the box less the margin).
struct MapSafetyBox {
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();
  mapping::McRayTracer::Stats traced;
  long long counted = 0;
  long long free = 0;             ///< p <= the safe set's free_max_probability
  long long free_in_surface = 0;  ///< ... whose centre is within half a cell of a surface
  long long safe = 0;             ///< the safe set calls them safe
  long long colliding_safe = 0;   ///< ... where the body sphere (checker radius) touches the world
  std::optional<double> believed_clearance_m;  ///< the safe set's clearance at the centre
  double true_clearance_m = 0.0;               ///< the mesh's, at the centre (searched to 2 m)
  std::vector<CollidingCell> listed;           ///< the first `list` colliding safe cells, z-major
};

/// Refills a grid centred on centre_W from `store` and measures it.
MapSafetyBox measureMapSafety(const mapping::GmmStore& store, const motion::CollisionChecker& checker,
                              const MapSafetyConfig& config, const Eigen::Vector3d& centre_W, int list = 0);

/// One component's sampled beams through a cell: how many pass it (misses: free there) and
/// how many end in it (hits, in-range components only).
struct CellBlame {
  mapping::GaussianComponent component;
  int misses = 0;
  int hits = 0;
};

/// The components whose sampled beams (McRayTracer::sample, as the refill casts them) cross the
/// cell holding p_W, most misses first: who made a cell free. Hits-first protection is not
/// applied (a beam is counted whether or not its batch protects the cell).
std::vector<CellBlame> blameCell(const mapping::GmmStore& store, const MapSafetyConfig& config, const Eigen::Vector3d& p_W);

/// Box centres whose interiors (box less the margin) tile the fence edge to edge.
std::vector<Eigen::Vector3d> tileFence(const MapSafetyConfig& config);

}  // namespace murmur::testing
