#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "world_sim/scene/triangle_mesh.h"

namespace murmur::scene {

/// One model placed in the world: where it is and which triangles of World::mesh it owns.
struct ModelPlacement {
  std::string name;                                      ///< instance name (SDF <name> or generated)
  std::string source;                                    ///< model://URI, file path, or generator part
  Eigen::Isometry3d T_W_M = Eigen::Isometry3d::Identity();  ///< model frame in W
  bool is_static = true;                                 ///< SDF <static>
  std::size_t first_triangle = 0;                        ///< first triangle index in World::mesh
  std::size_t triangle_count = 0;                        ///< number of consecutive triangles
};

/// The environment: all triangles in W (metres) plus per-model metadata. Immutable after loading.
struct World {
  TriangleMesh mesh;                   ///< every model's visual triangles, frame W, metres
  std::vector<ModelPlacement> models;  ///< in file (or generation) order
  Eigen::AlignedBox3d bounds_W;  ///< bounding box of mesh
  /// Where robots start when the scenario gives no start poses: free air of an entrance hall or
  /// start chamber, z from its floor up (frame W). Generators fill it; SDF and mesh worlds leave it empty.
  std::optional<Eigen::AlignedBox3d> start_region_W;
  std::vector<std::string> warnings;  ///< loader notes: unsupported elements skipped, frames ignored

  /// Appends a model's triangles (already in W) and records its placement.
  void addModel(ModelPlacement placement, const TriangleMesh& triangles_W);
  /// addModel for a generated part: a static placement at the origin named `name` from `source`.
  void addGenerated(std::string name, std::string source, const TriangleMesh& triangles_W);
  /// Recomputes bounds_W from the mesh.
  void updateBounds() { bounds_W = mesh.bounds(); }
};

/// A world (or one of its files or models) could not be loaded; the message names the file and model.
class WorldLoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace murmur::scene
