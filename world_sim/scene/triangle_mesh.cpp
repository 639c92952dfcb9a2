#include "world_sim/scene/triangle_mesh.h"

#include <cassert>

namespace murmur::scene {

std::uint32_t TriangleMesh::addVertex(const Eigen::Vector3d& p_W) {
  const auto index = static_cast<std::uint32_t>(vertexCount());
  vertices.push_back(static_cast<float>(p_W.x()));
  vertices.push_back(static_cast<float>(p_W.y()));
  vertices.push_back(static_cast<float>(p_W.z()));
  return index;
}

void TriangleMesh::addTriangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  assert(a < vertexCount() && b < vertexCount() && c < vertexCount());
  indices.push_back(a);
  indices.push_back(b);
  indices.push_back(c);
}

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Isometry3d& T_W_O) {
  const auto offset = static_cast<std::uint32_t>(vertexCount());
  vertices.reserve(vertices.size() + other.vertices.size());
  for (std::size_t i = 0; i < other.vertexCount(); ++i) addVertex(T_W_O * other.vertex(i));
  indices.reserve(indices.size() + other.indices.size());
  for (std::uint32_t index : other.indices) indices.push_back(index + offset);
}

void TriangleMesh::transform(const Eigen::Isometry3d& T_W_O, const Eigen::Vector3d& scale) {
  for (std::size_t i = 0; i < vertexCount(); ++i) {
    const Eigen::Vector3d p_W = T_W_O * vertex(i).cwiseProduct(scale);
    for (int k = 0; k < 3; ++k) vertices[3 * i + static_cast<std::size_t>(k)] = static_cast<float>(p_W[k]);
  }
  // A mirroring scale flips the winding; restore it so normals keep pointing outwards.
  if (scale.prod() < 0.0) {
    for (std::size_t t = 0; t < triangleCount(); ++t) std::swap(indices[3 * t + 1], indices[3 * t + 2]);
  }
}

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (std::size_t i = 0; i < vertexCount(); ++i) box.extend(vertex(i));
  return box;
}

}  // namespace murmur::scene
