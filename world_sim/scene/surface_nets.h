#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "world_sim/scene/triangle_mesh.h"

namespace murmur::scene {

/// Samples of a scalar field on a regular grid (frame W, metres): sample (i, j, k) lies at
/// origin_W + cell_m * (i, j, k) and is stored at index i + dims.x * (j + dims.y * k).
struct ScalarGrid {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  double cell_m = 1.0;
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();  ///< samples per axis
  std::vector<float> values;                       ///< dims.prod() samples

  /// Storage index of sample (i, j, k).
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(dims.x()) * (static_cast<std::size_t>(j) +
                                                                                static_cast<std::size_t>(dims.y()) * static_cast<std::size_t>(k));
  }
  /// Position of sample (i, j, k) in W.
  Eigen::Vector3d point(int i, int j, int k) const { return origin_W + cell_m * Eigen::Vector3d(i, j, k); }
  /// Position of the sample stored at `index`.
  Eigen::Vector3d pointAt(std::size_t index) const {
    const auto nx = static_cast<std::size_t>(dims.x()), ny = static_cast<std::size_t>(dims.y());
    return point(static_cast<int>(index % nx), static_cast<int>((index / nx) % ny), static_cast<int>(index / (nx * ny)));
  }
};

/// A grid edge whose two samples straddle the surface.
struct CrossingEdge {
  std::size_t inside = 0;     ///< storage index of the sample with the negative value
  std::size_t outside = 0;    ///< storage index of the other sample
  int axis = 0;               ///< 0, 1, 2: the edge runs along x, y or z
  bool inside_lower = false;  ///< the negative sample is the one at the lower coordinate along axis
};

/// Naive surface nets (S. Gibson, "Constrained elastic surface nets", 1998, without the
/// relaxation): one vertex in each cell the zero level set crosses, at the mean of the linear
/// crossings on its edges, and one quad per crossing edge joining the four cells around it, cut
/// along its shorter diagonal into two triangles whose winding faces the negative side. If every
/// sample on the grid's boundary is >= 0 the surface is closed. `route(edge)` picks the output
/// mesh of each quad (0 .. mesh_count - 1) or drops it (-1). Vertices are shared within a mesh.
std::vector<TriangleMesh> extractSurfaceNets(const ScalarGrid& grid, int mesh_count,
                                             const std::function<int(const CrossingEdge&)>& route);

}  // namespace murmur::scene
