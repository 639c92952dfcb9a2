#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace murmur::scene {

/// Indexed triangle soup in the world frame W, metres. Plain value type.
struct TriangleMesh {
  std::vector<float> vertices;         ///< x0, y0, z0, x1, ... (3 floats per vertex)
  std::vector<std::uint32_t> indices;  ///< i0, i1, i2 per triangle (3 per triangle)

  /// Number of vertices.
  std::size_t vertexCount() const { return vertices.size() / 3; }
  /// Number of triangles.
  std::size_t triangleCount() const { return indices.size() / 3; }
  /// Vertex i as a double vector.
  Eigen::Vector3d vertex(std::size_t i) const {
    return {vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]};
  }
  /// Corner k (0..2) of triangle t.
  Eigen::Vector3d corner(std::size_t t, int k) const { return vertex(indices[3 * t + static_cast<std::size_t>(k)]); }

  /// Adds a vertex (already in W), returns its index.
  std::uint32_t addVertex(const Eigen::Vector3d& p_W);
  /// Adds a triangle over existing vertex indices.
  void addTriangle(std::uint32_t a, std::uint32_t b, std::uint32_t c);
  /// Appends `other` with each vertex mapped by T_W_O (other's frame O into W).
  void append(const TriangleMesh& other, const Eigen::Isometry3d& T_W_O = Eigen::Isometry3d::Identity());
  /// Applies a per-axis scale, then T_W_O, to every vertex in place.
  void transform(const Eigen::Isometry3d& T_W_O, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());
  /// Axis-aligned bounding box of all vertices (empty box when there are none).
  Eigen::AlignedBox3d bounds() const;
};

}  // namespace murmur::scene
