#include "world_sim/scene/primitives.h"

#include <cmath>
#include <numbers>

namespace murmur::scene {

TriangleMesh makeBox(const Eigen::Vector3d& size_m) {
  TriangleMesh mesh;
  const Eigen::Vector3d h = 0.5 * size_m;
  for (int i = 0; i < 8; ++i) {
    mesh.addVertex({(i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z()});
  }
  // Faces as quads of corner indices, counter-clockwise seen from outside.
  constexpr std::uint32_t kQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                          {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : kQuads) {
    mesh.addTriangle(q[0], q[1], q[2]);
    mesh.addTriangle(q[0], q[2], q[3]);
  }
  return mesh;
}

TriangleMesh makeBoxBetween(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W) {
  TriangleMesh mesh = makeBox(hi_W - lo_W);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = 0.5 * (lo_W + hi_W);
  mesh.transform(T);
  return mesh;
}

TriangleMesh makeCylinder(double radius_m, double length_m, int segments) {
  TriangleMesh mesh;
  const double h = 0.5 * length_m;
  const std::uint32_t bottom = mesh.addVertex({0.0, 0.0, -h});
  const std::uint32_t top = mesh.addVertex({0.0, 0.0, h});
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    mesh.addVertex({radius_m * std::cos(a), radius_m * std::sin(a), -h});
    mesh.addVertex({radius_m * std::cos(a), radius_m * std::sin(a), h});
  }
  for (int i = 0; i < segments; ++i) {
    const auto b0 = static_cast<std::uint32_t>(2 + 2 * i);
    const auto b1 = static_cast<std::uint32_t>(2 + 2 * ((i + 1) % segments));
    mesh.addTriangle(b0, b1, b1 + 1);
    mesh.addTriangle(b0, b1 + 1, b0 + 1);
    mesh.addTriangle(bottom, b1, b0);
    mesh.addTriangle(top, b0 + 1, b1 + 1);
  }
  return mesh;
}

TriangleMesh makeSphere(double radius_m, int rings, int segments) {
  TriangleMesh mesh;
  for (int r = 0; r <= rings; ++r) {
    const double polar = std::numbers::pi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double az = 2.0 * std::numbers::pi * s / segments;
      mesh.addVertex(radius_m * Eigen::Vector3d(std::sin(polar) * std::cos(az), std::sin(polar) * std::sin(az),
                                                std::cos(polar)));
    }
  }
  const auto at = [segments](int r, int s) { return static_cast<std::uint32_t>(r * segments + (s % segments)); };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      if (r > 0) mesh.addTriangle(at(r, s), at(r + 1, s), at(r, s + 1));
      if (r + 1 < rings) mesh.addTriangle(at(r, s + 1), at(r + 1, s), at(r + 1, s + 1));
    }
  }
  return mesh;
}

TriangleMesh makePlane(const Eigen::Vector3d& normal, const Eigen::Vector2d& size_m) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), normal.normalized());
  TriangleMesh mesh;
  const double hx = 0.5 * size_m.x(), hy = 0.5 * size_m.y();
  mesh.addVertex(q * Eigen::Vector3d(-hx, -hy, 0.0));
  mesh.addVertex(q * Eigen::Vector3d(hx, -hy, 0.0));
  mesh.addVertex(q * Eigen::Vector3d(hx, hy, 0.0));
  mesh.addVertex(q * Eigen::Vector3d(-hx, hy, 0.0));
  mesh.addTriangle(0, 1, 2);
  mesh.addTriangle(0, 2, 3);
  return mesh;
}

}  // namespace murmur::scene
