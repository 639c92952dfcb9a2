// map_safety::MeshSolids against the exact geometry of the solids its meshes bound: unions of
// axis-aligned boxes (overlapping, touching, nested), a rotated box, a sphere, a mesh turned
// inside out (its outside is solid, as the tunnels' skin) and open pieces beside a box.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "deploy/map_safety/mesh_solids.h"
#include "world_sim/scene/primitives.h"

namespace murmur::map_safety {
namespace {

using Solid = std::function<bool(const Eigen::Vector3d&)>;

struct Box {
  Eigen::Vector3d lo, hi;
  bool contains(const Eigen::Vector3d& p) const { return (p.array() > lo.array()).all() && (p.array() < hi.array()).all(); }
};

scene::TriangleMesh boxesMesh(const std::vector<Box>& boxes) {
  scene::TriangleMesh mesh;
  for (const Box& b : boxes) mesh.append(scene::makeBoxBetween(b.lo, b.hi));
  return mesh;
}

scene::TriangleMesh insideOut(scene::TriangleMesh mesh) {
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) std::swap(mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]);
  return mesh;
}

// contains() at seeded random points of `region` agrees with `solid` (points in `skip` are not tested).
void expectPointsAgree(const MeshSolids& solids, const Solid& solid, const Box& region, const Solid& skip = {}) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int tested = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d p = region.lo + (region.hi - region.lo).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    if (skip && skip(p)) continue;
    ++tested;
    EXPECT_EQ(solids.contains(p), solid(p)) << p.transpose();
  }
  EXPECT_GT(tested, 1000);
}

// cellMask() on a grid agrees with `solid` at every cell centre.
void expectCellsAgree(const MeshSolids& solids, const Solid& solid, const Eigen::Vector3d& origin, double res,
                      const Eigen::Vector3i& dims) {
  const std::vector<std::uint8_t> mask = solids.cellMask(origin, res, dims);
  ASSERT_EQ(mask.size(), static_cast<std::size_t>(dims.prod()));
  std::size_t i = 0, inside = 0;
  for (int z = 0; z < dims.z(); ++z)
    for (int y = 0; y < dims.y(); ++y)
      for (int x = 0; x < dims.x(); ++x, ++i) {
        const Eigen::Vector3d c = origin + (Eigen::Vector3d(x, y, z).array() + 0.5).matrix() * res;
        EXPECT_EQ(mask[i] != 0, solid(c)) << c.transpose();
        inside += mask[i];
      }
  EXPECT_GT(inside, 0U);
  EXPECT_LT(inside, mask.size());
}

TEST(MeshSolids, AUnionOfOverlappingTouchingAndNestedBoxesIsInside) {
  const std::vector<Box> boxes = {{{0.0, 0.0, 0.0}, {2.0, 1.0, 1.0}},
                                  {{1.5, 0.5, 0.0}, {3.0, 1.5, 1.0}},   // overlaps the first
                                  {{-1.0, 0.0, 0.0}, {0.0, 1.0, 1.0}},  // shares its face x = 0
                                  {{0.2, 0.2, 0.2}, {0.6, 0.6, 0.6}}};  // nested in it
  const MeshSolids solids(boxesMesh(boxes));
  EXPECT_TRUE(solids.closed());
  EXPECT_FALSE(solids.solidOutside());
  const Solid solid = [&boxes](const Eigen::Vector3d& p) {
    for (const Box& b : boxes)
      if (b.contains(p)) return true;
    return false;
  };
  expectPointsAgree(solids, solid, {{-1.5, -0.5, -0.5}, {3.5, 2.0, 1.5}});
  // Cell centres 0.02 m or more from every face (faces on the grid's own round coordinates).
  expectCellsAgree(solids, solid, {-1.53, -0.47, -0.51}, 0.1, {50, 25, 20});
}

TEST(MeshSolids, ARotatedBoxAndASphereAreInside) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.3, -0.2, 0.5);
  const Eigen::Vector3d half(0.8, 0.5, 0.3);
  const Eigen::Vector3d sphere_c(3.0, 0.0, 0.0);
  constexpr double kRadius = 1.0;
  scene::TriangleMesh mesh;
  mesh.append(scene::makeBox(2.0 * half), T);
  Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
  S.translation() = sphere_c;
  mesh.append(scene::makeSphere(kRadius, 16, 32), S);
  const MeshSolids solids(mesh);
  EXPECT_TRUE(solids.closed());
  const Solid solid = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = T.inverse() * p;
    return (q.cwiseAbs().array() < half.array()).all() || (p - sphere_c).norm() < kRadius;
  };
  // The faceted sphere lies between 0.97 r (its flattest facets) and r: points there are not tested.
  const Solid band = [&](const Eigen::Vector3d& p) {
    const double d = (p - sphere_c).norm();
    return d > 0.97 * kRadius && d < kRadius;
  };
  expectPointsAgree(solids, solid, {{-1.5, -1.5, -1.5}, {4.5, 1.5, 1.5}}, band);
}

TEST(MeshSolids, AMeshTurnedInsideOutMakesItsOutsideSolid) {
  // A skin facing into the free space it encloses (as the tunnels' skin faces into the air),
  // with an outward box standing in that space.
  const Box air{{-5.0, -5.0, -1.0}, {5.0, 5.0, 3.0}};
  const Box crate{{0.0, 0.0, -1.0}, {1.0, 1.0, 1.0}};  // on the skin's floor
  scene::TriangleMesh mesh = insideOut(boxesMesh({air}));
  mesh.append(boxesMesh({crate}));
  const MeshSolids solids(mesh);
  EXPECT_TRUE(solids.closed());
  EXPECT_TRUE(solids.solidOutside());
  EXPECT_LT(solids.signedVolume_m3(), 0.0);
  const Solid solid = [&](const Eigen::Vector3d& p) { return !air.contains(p) || crate.contains(p); };
  expectPointsAgree(solids, solid, {{-7.0, -7.0, -3.0}, {7.0, 7.0, 5.0}});
}

TEST(MeshSolids, ASmallDefectKeepsTheOutsideSolidAMissingSideDoesNot) {
  const Box air{{-5.0, -5.0, -1.0}, {5.0, 5.0, 3.0}};
  scene::TriangleMesh crate = scene::makeBoxBetween({0.0, 0.0, -1.0}, {0.2, 0.2, -0.8});
  crate.indices.resize(crate.indices.size() - 3);  // one triangle of a 0.2 m crate missing
  scene::TriangleMesh holed = insideOut(boxesMesh({air}));
  holed.append(crate);
  const MeshSolids small_defect(holed);
  EXPECT_FALSE(small_defect.closed());
  EXPECT_LT(small_defect.netAreaFraction(), 1e-3);
  EXPECT_TRUE(small_defect.solidOutside());
  EXPECT_TRUE(small_defect.contains({0.0, 0.0, 4.0}));   // above the skin
  EXPECT_FALSE(small_defect.contains({2.0, 2.0, 1.0}));  // in the air
  const scene::TriangleMesh skin = insideOut(boxesMesh({air}));
  scene::TriangleMesh open_top = skin;
  open_top.indices.clear();
  for (std::size_t t = 0; t < skin.triangleCount(); ++t) {  // all but the two triangles of the top side
    if (skin.corner(t, 0).z() == air.hi.z() && skin.corner(t, 1).z() == air.hi.z() && skin.corner(t, 2).z() == air.hi.z()) continue;
    for (int k = 0; k < 3; ++k) open_top.indices.push_back(skin.indices[3 * t + static_cast<std::size_t>(k)]);
  }
  ASSERT_EQ(open_top.triangleCount(), 10U);
  const MeshSolids missing_side(open_top);
  EXPECT_GT(missing_side.netAreaFraction(), 0.1);
  EXPECT_FALSE(missing_side.solidOutside());
}

TEST(MeshSolids, OpenPiecesDoNotMakeAHalfSpaceSolid) {
  // A ground quad and a one-sided wall (no volume behind them), beside a closed box.
  const Box crate{{1.0, 1.0, 0.0}, {2.0, 2.0, 1.0}};
  scene::TriangleMesh mesh = boxesMesh({crate});
  mesh.append(scene::makePlane(Eigen::Vector3d::UnitZ(), {20.0, 20.0}));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(-3.0, 0.0, 1.0);
  mesh.append(scene::makePlane(-Eigen::Vector3d::UnitX(), {8.0, 2.0}), T);
  const MeshSolids solids(mesh);
  EXPECT_FALSE(solids.closed());
  EXPECT_FALSE(solids.solidOutside());
  expectPointsAgree(solids, [&](const Eigen::Vector3d& p) { return crate.contains(p); }, {{-6.0, -4.0, -2.0}, {4.0, 4.0, 2.0}});
}

}  // namespace
}  // namespace murmur::map_safety
