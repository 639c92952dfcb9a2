#include <map>
#include <utility>

#include <gtest/gtest.h>

#include "world_sim/scene/surface_nets.h"

namespace murmur::scene {
namespace {

constexpr double kRadiusM = 2.0;
constexpr double kCellM = 0.25;
constexpr double kOnSurfaceTolM = 0.05;

/// A spherical cavity of kRadiusM at the origin: negative inside.
ScalarGrid sphere() {
  ScalarGrid g;
  g.cell_m = kCellM;
  g.origin_W = Eigen::Vector3d::Constant(-3.0);
  g.dims = Eigen::Vector3i::Constant(static_cast<int>(6.0 / kCellM) + 1);
  g.values.resize(static_cast<std::size_t>(g.dims.prod()));
  for (int k = 0; k < g.dims.z(); ++k)
    for (int j = 0; j < g.dims.y(); ++j)
      for (int i = 0; i < g.dims.x(); ++i) g.values[g.index(i, j, k)] = static_cast<float>(g.point(i, j, k).norm() - kRadiusM);
  return g;
}

Eigen::Vector3d normalOf(const TriangleMesh& m, std::size_t t) {
  return (m.corner(t, 1) - m.corner(t, 0)).cross(m.corner(t, 2) - m.corner(t, 0));
}

TEST(SurfaceNets, SphereIsClosedOrientedAndOnTheSurface) {
  const std::vector<TriangleMesh> out = extractSurfaceNets(sphere(), 1, [](const CrossingEdge&) { return 0; });
  ASSERT_EQ(out.size(), 1U);
  const TriangleMesh& m = out[0];
  ASSERT_GT(m.triangleCount(), 500U);
  for (std::size_t v = 0; v < m.vertexCount(); ++v) EXPECT_NEAR(m.vertex(v).norm(), kRadiusM, kOnSurfaceTolM);
  // Closed and consistently wound: every directed edge appears once, its reverse once.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    for (int k = 0; k < 3; ++k) ++directed[{m.indices[3 * t + k], m.indices[3 * t + (k + 1) % 3]}];
    // Faces look into the cavity (the negative side).
    EXPECT_LT(normalOf(m, t).dot(m.corner(t, 0)), 0.0);
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(directed.count({edge.second, edge.first}), 1U);
  }
}

TEST(SurfaceNets, RouteSplitsAndDropsFaces) {
  const ScalarGrid g = sphere();
  const std::size_t all = extractSurfaceNets(g, 1, [](const CrossingEdge&) { return 0; })[0].triangleCount();
  // Vertical edges with the air below are the cavity's roof: mesh 1; x edges dropped.
  const std::vector<TriangleMesh> out = extractSurfaceNets(g, 2, [](const CrossingEdge& e) {
    if (e.axis == 0) return -1;
    return e.axis == 2 && e.inside_lower ? 1 : 0;
  });
  ASSERT_EQ(out.size(), 2U);
  EXPECT_GT(out[1].triangleCount(), 0U);
  EXPECT_LT(out[0].triangleCount() + out[1].triangleCount(), all);
  Eigen::Vector3d facing = Eigen::Vector3d::Zero();
  for (std::size_t t = 0; t < out[1].triangleCount(); ++t) {
    EXPECT_GT(out[1].corner(t, 0).z(), -kCellM);
    facing += normalOf(out[1], t);
  }
  EXPECT_LT(facing.z(), -0.9 * facing.norm());  // a roof faces down
}

}  // namespace
}  // namespace murmur::scene
