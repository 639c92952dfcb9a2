#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "world_sim/scene/triangle_mesh.h"

namespace murmur::map_safety {

/// Which points of W lie inside the solids a triangle mesh bounds, by winding numbers along
/// axis-parallel rays: a ray from outside the mesh that crosses a triangle against its normal
/// enters a solid (+1), along its normal leaves one (-1). A point is inside when its winding
/// number is above zero along at least two of the three axes; the vote keeps open pieces of a
/// mesh (a ground quad, a one-sided wall) from making a half-space solid. Overlapping and
/// nested solids add up, so their union is inside. Faces must point out of the solid (world_sim's
/// boxes and procedural worlds do). A watertight mesh (its faces' area vectors cancel to within
/// 1 % of its area) whose signed volume is negative encloses free space with its faces turned
/// inward (the tunnels' skin): then the outside of the mesh is solid. Built once, then const and
/// thread-safe.
class MeshSolids {
 public:
  /// Copies the triangles (degenerate ones dropped) and decides where the outside is.
  explicit MeshSolids(const scene::TriangleMesh& mesh_W);

  /// Per cell of the grid (cell (i, j, k) spans origin_W + (i, j, k) * resolution_m plus one
  /// cell; x fastest), 1 when the cell's centre is inside a solid, else 0.
  std::vector<std::uint8_t> cellMask(const Eigen::Vector3d& origin_W, double resolution_m,
                                     const Eigen::Vector3i& dims) const;
  /// True when p_W is inside a solid.
  bool contains(const Eigen::Vector3d& p_W) const;

  /// True when every edge of the mesh is shared by faces of opposite winding (by position).
  bool closed() const { return open_edges_ == 0 && !triangles_.empty(); }
  /// Edges not matched by a face of opposite winding: holes, open pieces, flipped faces.
  std::size_t openEdges() const { return open_edges_; }
  /// True when the outside of the mesh is solid (a watertight mesh of negative signed volume).
  bool solidOutside() const { return outside_winding_ > 0; }
  /// Signed volume enclosed by the faces, m^3 (independent of the reference point only when
  /// the faces' area vectors sum to zero: see netAreaFraction).
  double signedVolume_m3() const { return signed_volume_m3_; }
  /// |sum of the faces' area vectors| / their total area: 0 for a watertight surface (T-junctions
  /// included), 1 for a flat open piece.
  double netAreaFraction() const { return net_area_fraction_; }

 private:
  struct Triangle {
    Eigen::Vector3d a, b, c;
    Eigen::Vector3d normal;  ///< (b - a) x (c - a), not normalised
    Eigen::AlignedBox3d box;
  };

  std::vector<Triangle> triangles_;
  std::size_t open_edges_ = 0;
  double signed_volume_m3_ = 0.0;
  double net_area_fraction_ = 1.0;
  int outside_winding_ = 0;
};

}  // namespace murmur::map_safety
