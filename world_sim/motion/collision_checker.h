#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/config/config_issues.h"
#include "world_sim/scene/triangle_mesh.h"

namespace murmur::motion {

/// Closest point to p on triangle (a, b, c) (exact, double precision).
Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c);

/// Sphere-versus-triangles test for a robot of radius radius_m (frame W, metres). Built once over a
/// static mesh, then const and thread-safe.
///
/// Why a uniform grid and sampled sweeps rather than Embree's rtcCollide / a BVH: queries are a
/// handful of small spheres per tick, so a grid of triangle lists with cells near the robot size
/// answers each sphere from <= 8 cells with exact sphere-triangle distances, and is easy to check
/// against a brute-force oracle. A swept segment is sampled at spacing <= radius / 2 (see
/// Config::sweep_spacing_fraction): any obstacle that blocks the sphere's swept volume comes within
/// radius of some sample minus at most spacing / 2, so the checker's inflated test at the samples
/// (radius kept, no shrinking) catches every wall thicker than zero the robot would pass through.
class CollisionChecker {
 public:
  struct Config {
    double radius_m = 0.3;                ///< robot sphere radius (the planner keeps 0.5 m: this plus two half cell diagonals)
    double cell_size_m = 0.5;             ///< grid cell edge; grown automatically for huge worlds
    double sweep_spacing_fraction = 0.5;  ///< sample spacing along a segment, as a fraction of radius

    template <class V>
    void visitFields(V& v) {
      v("radius_m", radius_m); v("cell_size_m", cell_size_m); v("sweep_spacing_fraction", sweep_spacing_fraction);
    }
    void validate(murmur::config::Issues& issues) const;
  };

  /// A stopped sphere rests at most this far along the segment before its first blocked point.
  static constexpr double kStopResolutionM = 0.005;

  /// Outcome of moving the sphere along a segment.
  struct SweepResult {
    bool collided = false;
    Eigen::Vector3d last_free_W = Eigen::Vector3d::Zero();  ///< last free point before contact (the end if none, the start if the first step is blocked)
    double free_fraction = 1.0;                             ///< of the segment travelled before contact
  };

  /// Copies the mesh and bins its triangles into a uniform grid (cells of about cell_size_m).
  CollisionChecker(scene::TriangleMesh mesh_W, const Config& config);

  /// True when the sphere of radius_m at p_W touches no triangle.
  bool isFree(const Eigen::Vector3d& p_W) const { return clearance(p_W, config_.radius_m) > config_.radius_m; }
  /// Distance from p_W to the nearest triangle, searched up to search_m (returns > search_m if none closer).
  double clearance(const Eigen::Vector3d& p_W, double search_m) const;
  /// Moves the sphere from a_W to b_W; on contact stops at a free point within kStopResolutionM
  /// before the first blocked sample (bisected between it and the free sample before it), so a
  /// stopped sphere's clearance is at most radius_m + kStopResolutionM. a_W is assumed free.
  SweepResult sweep(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const;
  /// The configuration it was built with.
  const Config& config() const { return config_; }

 private:
  Config config_;
  scene::TriangleMesh mesh_;
  Eigen::Vector3d origin_W_;
  double cell_m_ = 0.5;
  Eigen::Vector3i dims_;
  std::vector<std::uint32_t> cell_start_;  // CSR offsets, dims product + 1
  std::vector<std::uint32_t> cell_tris_;   // triangle ids per cell
};

}  // namespace murmur::motion
