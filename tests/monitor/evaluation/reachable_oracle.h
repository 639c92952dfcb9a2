#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <deque>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "monitor/evaluation/cell_lattice.h"
#include "world_sim/motion/collision_checker.h"
#include "world_sim/scene/primitives.h"
#include "world_sim/scene/triangle_mesh.h"

namespace murmur::monitor::testing {

/// Brute force: every cell's centre against every triangle (exact point-triangle distance), then
/// a plain 6-connected BFS from the seeds, under the seed rule of ReachableVolume::compute (the
/// containing cell, else the nearest free cell of its 3 x 3 x 3 neighbourhood, first in index order).
/// One flag per lattice cell.
inline std::vector<char> bruteForceReachable(const scene::TriangleMesh& mesh, const CellLattice& lattice,
                                             const Eigen::AlignedBox3d& region, const std::vector<Eigen::Vector3d>& seeds,
                                             double radius_m) {
  std::vector<char> free(lattice.cellCount(), 0);
  for (long k = 0; k < lattice.dims[2]; ++k)
    for (long j = 0; j < lattice.dims[1]; ++j)
      for (long i = 0; i < lattice.dims[0]; ++i) {
        const Eigen::Vector3d p = lattice.centre_W(i, j, k);
        if (!region.contains(p)) continue;
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
          nearest = std::min(nearest, (motion::closestPointOnTriangle(p, mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2)) - p).norm());
        free[lattice.index(i, j, k)] = nearest > radius_m ? 1 : 0;
      }
  auto isFree = [&](long i, long j, long k) { return lattice.contains(i, j, k) && free[lattice.index(i, j, k)] != 0; };
  std::vector<char> reached(lattice.cellCount(), 0);
  std::deque<std::array<long, 3>> queue;
  for (const Eigen::Vector3d& p : seeds) {
    const std::array<long, 3> c = lattice.cellContaining(p);
    std::array<long, 3> start = c;
    bool found = isFree(c[0], c[1], c[2]);
    double best = std::numeric_limits<double>::infinity();
    if (!found) {
      for (long k = c[2] - 1; k <= c[2] + 1; ++k)
        for (long j = c[1] - 1; j <= c[1] + 1; ++j)
          for (long i = c[0] - 1; i <= c[0] + 1; ++i) {
            const double d = (lattice.centre_W(i, j, k) - p).squaredNorm();
            if (isFree(i, j, k) && d < best) {
              best = d;
              start = {i, j, k};
              found = true;
            }
          }
    }
    if (!found || reached[lattice.index(start[0], start[1], start[2])]) continue;
    reached[lattice.index(start[0], start[1], start[2])] = 1;
    queue.push_back(start);
  }
  constexpr long kSteps[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  while (!queue.empty()) {
    const auto [i, j, k] = queue.front();
    queue.pop_front();
    for (const auto& s : kSteps) {
      const long a = i + s[0], b = j + s[1], c = k + s[2];
      if (!isFree(a, b, c) || reached[lattice.index(a, b, c)]) continue;
      reached[lattice.index(a, b, c)] = 1;
      queue.push_back({a, b, c});
    }
  }
  return reached;
}

/// Appends the closed surface of the axis-aligned box lo..hi (12 triangles).
inline void addBox(scene::TriangleMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = 0.5 * (lo + hi);
  mesh.append(scene::makeBox(hi - lo), T);
}

/// The lattice of cells of edge res_m covering box rounded outwards from origin_W.
inline CellLattice latticeOver(const Eigen::AlignedBox3d& box, double res_m) {
  CellLattice l;
  l.origin_W = box.min();
  l.resolution_m = res_m;
  for (int a = 0; a < 3; ++a) l.dims[static_cast<std::size_t>(a)] = static_cast<long>(std::ceil(box.sizes()[a] / res_m - 1e-9));
  return l;
}

}  // namespace murmur::monitor::testing
