#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "deploy/map_safety/cell_blame.h"
#include "deploy/map_safety/mesh_solids.h"
#include "robot_agent/app/mc_seed.h"
#include "robot_agent/mapping/gmm/gmm_store.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"
#include "robot_agent/mapping/update/mc_ray_tracer.h"
#include "robot_agent/planning/safe_set.h"
#include "world_sim/motion/collision_checker.h"
#include "world_sim/scene/triangle_mesh.h"

namespace murmur::map_safety {

/// Cell counts over the counted cells of one box, or summed over boxes.
struct SafetyCounts {
  long long counted = 0;                  ///< cells inside the fence and the box less its margin
  long long free = 0;                     ///< p <= the safe set's free_max_probability
  long long free_in_surface = 0;          ///< ... whose centre is within half a cell of a triangle
  long long free_in_solid = 0;            ///< ... whose centre is inside a solid
  long long safe = 0;                     ///< the safe set lets the body's centre occupy them
  long long colliding_safe = 0;           ///< ... where the body touches a triangle or is inside a solid
  long long colliding_safe_in_solid = 0;  ///< ... of those, the cells inside a solid
  long long unknown = 0;                  ///< no refilled beam touched them (p = 0.5 exactly)
  long long unknown_open = 0;             ///< ... whose centre is outside every solid and off every surface

  SafetyCounts& operator+=(const SafetyCounts& other);
};

/// What the planner believes at one point against the world.
struct PointCheck {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  std::optional<double> believed_clearance_m;  ///< SafeSet::clearance_m (nullopt outside the grid)
  double true_clearance_m = 0.0;               ///< distance to the nearest triangle, searched to 2 m
  bool in_solid = false;                       ///< the point is inside a solid of the mesh
};

/// One colliding safe cell: where, what the grid held, and the two clearances.
struct CollidingCell {
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();
  float p = 0.0F;                     ///< the cell's occupancy probability after the refill
  double believed_clearance_m = 0.0;  ///< the safe set's distance at the cell
  double true_clearance_m = 0.0;      ///< to the nearest triangle (searched to body radius + a cell)
  bool in_solid = false;
};

/// One refilled local grid against the world.
struct BoxReport {
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();
  mapping::McRayTracer::Stats traced;  ///< what the refill cast
  SafetyCounts counts;
  PointCheck centre;                   ///< the two views at the box's centre
  std::vector<CollidingCell> listed;   ///< the first `list` colliding safe cells, z-major
};

/// The components whose beams cross the cell holding p_W.
struct BlameReport {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  std::vector<CellBlame> components;  ///< most misses first
};

/// What to measure.
struct Request {
  std::vector<Eigen::Vector3d> at_W;     ///< boxes centred on these points
  bool tile = false;                      ///< also boxes tiling the geofence (needs one)
  std::vector<Eigen::Vector3d> blame_W;   ///< cells to blame
  int list = 0;                           ///< colliding safe cells listed per box
};

/// Everything measured on one store.
struct Report {
  std::size_t components = 0;     ///< in the store
  std::size_t at_boxes = 0;       ///< boxes[0, at_boxes) are the request's at_W, the rest tiles
  std::vector<BoxReport> boxes;
  SafetyCounts total;             ///< summed over every box
  std::vector<BlameReport> blames;
};

/// How safe a saved map is to fly in, against the world's true geometry: a local grid is
/// refilled from the store as the robot refills it (McRayTracer::traceCells with the robot's
/// seed), turned into the planner's snapshot (GridSnapshotBuilder, planning::fenceOutside) and
/// safe set (planning::SafeSet), and every counted cell is checked against the mesh: a safe
/// cell collides when the body sphere there touches a triangle (motion::CollisionChecker) or
/// its centre is inside a solid (MeshSolids). What the robot adds at run time (carved start
/// and trail, bumper contacts, settled cells) is not in a saved map and not applied. Const and
/// thread-safe once built.
class MapSafety {
 public:
  struct Config {
    mapping::OccupancyGrid::Config grid;     ///< the robot's local grid (mapping.grid)
    mapping::McRayTracer::Config mc;         ///< the refill (mapping.mc)
    planning::SafeSet::Config safe;          ///< the planner's safe set (planning.planner.safe_set)
    motion::CollisionChecker::Config body;   ///< the body sphere (sim.collision)
    /// The planner's geofence (planning.geofence_min_m / max_m); min > max: none.
    Eigen::Vector3d fence_min_m{1.0, 1.0, 1.0};
    Eigen::Vector3d fence_max_m{-1.0, -1.0, -1.0};
    std::uint64_t seed = robot_agent::kMcSeed;  ///< the robot's MC seed

    /// True when a geofence is set.
    bool hasFence() const;
    /// Cells nearer a face of their box than this are not counted: the safe set cannot see
    /// obstacles beyond the face (the collision radius plus a cell).
    double marginM() const { return safe.collision_radius_m + grid.resolution_m; }
    void validate(config::Issues& issues) const;
  };

  /// Bins the mesh for the body checks and decides its solids. Asserts a valid config.
  MapSafety(const scene::TriangleMesh& mesh_W, const Config& config);

  /// Refills a grid centred on centre_W from `store` and measures it; lists up to `list`
  /// colliding safe cells. The store's sigma_extent must be >= mc.truncate_sigma.
  BoxReport measureBox(const mapping::GmmStore& store, const Eigen::Vector3d& centre_W, int list = 0) const;
  /// Measures every box of the request, then blames its cells; on_box (if set) is called after
  /// each box with its index and the number of boxes.
  Report measure(const mapping::GmmStore& store, const Request& request,
                 const std::function<void(const BoxReport&, std::size_t, std::size_t)>& on_box = {}) const;
  /// Box centres whose counted interiors (box less the margin) tile the fence edge to edge.
  std::vector<Eigen::Vector3d> tileFence() const;

  const Config& config() const { return config_; }
  /// The solids of the world's mesh.
  const MeshSolids& solids() const { return solids_; }

 private:
  Config config_;
  motion::CollisionChecker checker_;
  MeshSolids solids_;
};

}  // namespace murmur::map_safety
