#include "world_sim/scene/surface_nets.h"

#include <array>
#include <cassert>

namespace murmur::scene {

std::vector<TriangleMesh> extractSurfaceNets(const ScalarGrid& grid, int mesh_count,
                                             const std::function<int(const CrossingEdge&)>& route) {
  assert(grid.values.size() == static_cast<std::size_t>(grid.dims.prod()));
  const int nx = grid.dims.x(), ny = grid.dims.y(), nz = grid.dims.z();
  std::vector<TriangleMesh> meshes(static_cast<std::size_t>(mesh_count));
  if (nx < 2 || ny < 2 || nz < 2) return meshes;
  const auto inside = [&](std::size_t s) { return grid.values[s] < 0.0F; };
  const auto cellIndex = [&](int i, int j, int k) {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(nx - 1) * (static_cast<std::size_t>(j) +
                                                                              static_cast<std::size_t>(ny - 1) * static_cast<std::size_t>(k));
  };

  // One vertex per crossed cell, at the mean of its edge crossings.
  std::vector<std::int32_t> cell_vertex(static_cast<std::size_t>(nx - 1) * (ny - 1) * (nz - 1), -1);
  std::vector<Eigen::Vector3d> vertices;
  for (int k = 0; k + 1 < nz; ++k) {
    for (int j = 0; j + 1 < ny; ++j) {
      for (int i = 0; i + 1 < nx; ++i) {
        std::array<double, 8> v{};
        int negatives = 0;
        for (int c = 0; c < 8; ++c) {
          v[static_cast<std::size_t>(c)] = grid.values[grid.index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))];
          negatives += v[static_cast<std::size_t>(c)] < 0.0 ? 1 : 0;
        }
        if (negatives == 0 || negatives == 8) continue;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int count = 0;
        for (int c = 0; c < 8; ++c) {
          for (int axis = 0; axis < 3; ++axis) {
            const int d = c | (1 << axis);
            if (d == c) continue;
            const double a = v[static_cast<std::size_t>(c)], b = v[static_cast<std::size_t>(d)];
            if ((a < 0.0) == (b < 0.0)) continue;
            Eigen::Vector3d p(c & 1, (c >> 1) & 1, (c >> 2) & 1);
            p[axis] = a / (a - b);
            sum += p;
            ++count;
          }
        }
        cell_vertex[cellIndex(i, j, k)] = static_cast<std::int32_t>(vertices.size());
        vertices.push_back(grid.point(i, j, k) + grid.cell_m * sum / count);
      }
    }
  }

  // One quad per crossing edge; its four cells all hold vertices.
  std::vector<std::vector<std::uint32_t>> triangles(static_cast<std::size_t>(mesh_count));
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const Eigen::Vector3i a(i, j, k);
        const std::size_t sa = grid.index(i, j, k);
        for (int axis = 0; axis < 3; ++axis) {
          const int u = (axis + 1) % 3, w = (axis + 2) % 3;
          if (a[axis] + 1 >= grid.dims[axis] || a[u] < 1 || a[w] < 1 || a[u] + 1 >= grid.dims[u] || a[w] + 1 >= grid.dims[w]) continue;
          Eigen::Vector3i b = a;
          ++b[axis];
          const std::size_t sb = grid.index(b.x(), b.y(), b.z());
          if (inside(sa) == inside(sb)) continue;
          const CrossingEdge edge{inside(sa) ? sa : sb, inside(sa) ? sb : sa, axis, inside(sa)};
          const int target = route(edge);
          if (target < 0) continue;
          std::array<std::uint32_t, 4> q{};
          constexpr int kAround[4][2] = {{-1, -1}, {0, -1}, {0, 0}, {-1, 0}};
          for (int n = 0; n < 4; ++n) {
            Eigen::Vector3i c = a;
            c[u] += kAround[n][0];
            c[w] += kAround[n][1];
            const std::int32_t id = cell_vertex[cellIndex(c.x(), c.y(), c.z())];
            assert(id >= 0);
            q[static_cast<std::size_t>(n)] = static_cast<std::uint32_t>(id);
          }
          const auto p = [&](int n) { return vertices[q[static_cast<std::size_t>(n)]]; };
          Eigen::Vector3d facing = Eigen::Vector3d::Zero();
          facing[axis] = edge.inside_lower ? -1.0 : 1.0;
          if ((p(2) - p(0)).cross(p(3) - p(1)).dot(facing) < 0.0) std::swap(q[1], q[3]);
          const bool first_diagonal = (p(0) - p(2)).squaredNorm() <= (p(1) - p(3)).squaredNorm();
          const std::array<int, 6> order = first_diagonal ? std::array<int, 6>{0, 1, 2, 0, 2, 3}
                                                          : std::array<int, 6>{1, 2, 3, 1, 3, 0};
          for (int n : order) triangles[static_cast<std::size_t>(target)].push_back(q[static_cast<std::size_t>(n)]);
        }
      }
    }
  }

  // Each mesh keeps the vertices its triangles use, in first-use order.
  std::vector<std::int32_t> local(vertices.size(), -1);
  for (std::size_t m = 0; m < triangles.size(); ++m) {
    TriangleMesh& mesh = meshes[m];
    std::vector<std::uint32_t> used;
    for (std::uint32_t g : triangles[m]) {
      if (local[g] < 0) {
        local[g] = static_cast<std::int32_t>(mesh.addVertex(vertices[g]));
        used.push_back(g);
      }
      mesh.indices.push_back(static_cast<std::uint32_t>(local[g]));
    }
    for (std::uint32_t g : used) local[g] = -1;
  }
  return meshes;
}

}  // namespace murmur::scene
