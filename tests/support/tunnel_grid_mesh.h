#pragma once

// A mine-like test world: a grid of tunnels through a box of rock (room-and-pillar), faceted
// walls with rough vertices. Used by the reachable-volume benchmark and its tunnel test.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "world_sim/scene/triangle_mesh.h"

namespace murmur::testing {

/// The tunnel grid's layout: tunnels along y every spacing_x_m, along x every spacing_y_m, each
/// as high as the box; the rock between them is pillars.
struct TunnelGrid {
  double size_x_m = 250.0;
  double size_y_m = 330.0;
  double height_m = 3.0;
  double spacing_x_m = 25.0;  ///< between north-south tunnels
  double spacing_y_m = 30.0;  ///< between east-west tunnels
  std::vector<double> widths_m{2.0, 2.5, 3.0};  ///< cycled over the tunnels
  double wall_facet_m = 1.0;
  double floor_facet_m = 2.0;
  double roughness_m = 0.05;  ///< vertices moved along the face normal by up to this
};

/// A rectangle corner + u * su + v * sv (u, v in [0, 1]), faceted about every facet_m, each
/// vertex moved along the normal by a uniform offset in [-roughness, roughness].
inline void addFacetedRect(scene::TriangleMesh& mesh, const Eigen::Vector3d& corner, const Eigen::Vector3d& su, const Eigen::Vector3d& sv,
                    double facet_m, double roughness_m, std::mt19937& rng) {
  std::uniform_real_distribution<double> offset(-roughness_m, roughness_m);
  const Eigen::Vector3d normal = su.cross(sv).normalized();
  const int nu = std::max(1, static_cast<int>(std::round(su.norm() / facet_m)));
  const int nv = std::max(1, static_cast<int>(std::round(sv.norm() / facet_m)));
  const auto first = static_cast<std::uint32_t>(mesh.vertexCount());
  for (int v = 0; v <= nv; ++v)
    for (int u = 0; u <= nu; ++u)
      mesh.addVertex(corner + su * (static_cast<double>(u) / nu) + sv * (static_cast<double>(v) / nv) + offset(rng) * normal);
  const auto at = [&](int u, int v) { return first + static_cast<std::uint32_t>(v * (nu + 1) + u); };
  for (int v = 0; v < nv; ++v)
    for (int u = 0; u < nu; ++u) {
      mesh.addTriangle(at(u, v), at(u + 1, v), at(u + 1, v + 1));
      mesh.addTriangle(at(u, v), at(u + 1, v + 1), at(u, v + 1));
    }
}

/// Intervals of rock between the tunnels along one axis: [0, first tunnel), ..., (last, size].
inline std::vector<std::pair<double, double>> pillarSpans(double size_m, double spacing_m, const std::vector<double>& widths_m) {
  std::vector<std::pair<double, double>> spans;
  double from = 0.0;
  int n = 0;
  for (double c = 0.5 * spacing_m; c < size_m; c += spacing_m, ++n) {
    const double w = widths_m[static_cast<std::size_t>(n) % widths_m.size()];
    spans.emplace_back(from, c - 0.5 * w);
    from = c + 0.5 * w;
  }
  spans.emplace_back(from, size_m);
  return spans;
}

/// The tunnel grid's mesh: the box's floor, ceiling and outer walls, and the pillars' side walls.
inline scene::TriangleMesh tunnelGridMesh(const TunnelGrid& g, std::uint32_t seed) {
  std::mt19937 rng(seed);
  scene::TriangleMesh mesh;
  const Eigen::Vector3d X(g.size_x_m, 0, 0), Y(0, g.size_y_m, 0), Z(0, 0, g.height_m);
  addFacetedRect(mesh, Eigen::Vector3d::Zero(), Y, X, g.floor_facet_m, g.roughness_m, rng);  // floor
  addFacetedRect(mesh, Z, X, Y, g.floor_facet_m, g.roughness_m, rng);                       // ceiling
  addFacetedRect(mesh, Eigen::Vector3d::Zero(), X, Z, g.wall_facet_m, g.roughness_m, rng);  // outer walls
  addFacetedRect(mesh, Y, Z, X, g.wall_facet_m, g.roughness_m, rng);
  addFacetedRect(mesh, Eigen::Vector3d::Zero(), Z, Y, g.wall_facet_m, g.roughness_m, rng);
  addFacetedRect(mesh, X, Y, Z, g.wall_facet_m, g.roughness_m, rng);
  for (const auto& [x0, x1] : pillarSpans(g.size_x_m, g.spacing_x_m, g.widths_m)) {
    for (const auto& [y0, y1] : pillarSpans(g.size_y_m, g.spacing_y_m, g.widths_m)) {
      const Eigen::Vector3d dx(x1 - x0, 0, 0), dy(0, y1 - y0, 0);
      const Eigen::Vector3d lo(x0, y0, 0);
      addFacetedRect(mesh, lo, dx, Z, g.wall_facet_m, g.roughness_m, rng);
      addFacetedRect(mesh, lo + dy, Z, dx, g.wall_facet_m, g.roughness_m, rng);
      addFacetedRect(mesh, lo, Z, dy, g.wall_facet_m, g.roughness_m, rng);
      addFacetedRect(mesh, lo + dx, dy, Z, g.wall_facet_m, g.roughness_m, rng);
    }
  }
  return mesh;
}

inline double tunnelLength_m(const TunnelGrid& g) {
  const auto ns = static_cast<double>(pillarSpans(g.size_x_m, g.spacing_x_m, g.widths_m).size() - 1);
  const auto ew = static_cast<double>(pillarSpans(g.size_y_m, g.spacing_y_m, g.widths_m).size() - 1);
  return ns * g.size_y_m + ew * g.size_x_m;
}

}  // namespace murmur::testing
