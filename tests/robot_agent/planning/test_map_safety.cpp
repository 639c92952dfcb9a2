// The map_safety measure (tests/support/map_safety.h) against a world whose answer is known:
// a solid block 1 m thick, a map that models its front face, and a map whose free-space beams
// pass through it. The measure must find no colliding safe cell in the first and find them,
// inside and just behind the block, in the second.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "tests/support/map_safety.h"
#include "world_sim/scene/primitives.h"

namespace murmur::testing {
namespace {

using mapping::ComponentId;
using mapping::GaussianComponent;

constexpr double kFront = 1.02;  // the block spans x in [1.02, 2.02] (faces mid-cell), y and z +-2.5 m
constexpr double kBack = 2.02;
constexpr float kSensorX = -0.9F;  // every component was seen from (kSensorX, 0, 0)

scene::TriangleMesh block() {
  scene::TriangleMesh mesh;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.5 * (kFront + kBack), 0.0, 0.0);
  mesh.append(scene::makeBox({kBack - kFront, 5.0, 5.0}), T);
  return mesh;
}

// A flat patch at x = x_m (1-sigma 0.6 m across), seen from the sensor.
GaussianComponent patch(std::uint32_t counter, double x_m, bool in_range) {
  GaussianComponent c;
  c.id = ComponentId::make(1, 1, counter);
  c.support = 4000.0F;
  c.origin_W = Eigen::Vector3f(kSensorX, 0.0F, 0.0F);
  c.mean_W = Eigen::Vector3f(static_cast<float>(x_m), 0.0F, 0.0F);
  c.covariance = Eigen::Vector3f(1e-4F, 0.36F, 0.36F).asDiagonal();
  c.in_range = in_range;
  return c;
}

MapSafetyConfig smallGrid() {
  MapSafetyConfig config;
  config.grid.size_x_cells = config.grid.size_y_cells = config.grid.size_z_cells = 40;  // 4 m, centred on (1, 0, 0)
  return config;
}

class MapSafety : public ::testing::Test {
 protected:
  motion::CollisionChecker checker{block(), motion::CollisionChecker::Config{}};
  MapSafetyConfig config = smallGrid();
  const Eigen::Vector3d centre{1.0, 0.0, 0.0};
};

TEST_F(MapSafety, AMapOfTheFrontFaceLeavesNoCollidingSafeCell) {
  mapping::GmmStore store;
  ASSERT_EQ(store.insert(patch(1, kFront, true)), mapping::GmmStore::Status::kOk);
  const MapSafetyBox box = measureMapSafety(store, checker, config, centre, 10);
  EXPECT_GT(box.safe, 100);  // the middle of the space between the sensor and the face
  EXPECT_EQ(box.colliding_safe, 0);
  // (A few cells of the face's own layer may read free: slanted beams cross them before they
  // end in a neighbour, and a cell that holds no sample takes only misses. They are within the
  // collision radius of the face's other cells, so none is safe.)
  // Inside the block the grid holds nothing (unknown): the planner may not go there.
  const MapSafetyBox inside = measureMapSafety(store, checker, config, {kBack - 0.22, 0.0, 0.0});
  ASSERT_TRUE(inside.believed_clearance_m.has_value());
  EXPECT_LT(*inside.believed_clearance_m, config.safe.collision_radius_m);
}

TEST_F(MapSafety, FreeBeamsThroughTheBlockMakeCollidingSafeCellsInsideAndBehindIt) {
  mapping::GmmStore store;
  ASSERT_EQ(store.insert(patch(1, kFront, true)), mapping::GmmStore::Status::kOk);
  ASSERT_EQ(store.insert(patch(2, 2.9, false)), mapping::GmmStore::Status::kOk);  // no-return ends behind the block
  const MapSafetyBox box = measureMapSafety(store, checker, config, centre, 50);
  EXPECT_GT(box.colliding_safe, 100);
  EXPECT_GT(box.free_in_surface, 100);  // the back face's cells read free
  ASSERT_FALSE(box.listed.empty());
  for (const CollidingCell& c : box.listed) {
    // Every colliding safe cell is one the body would touch: inside the block or within a body
    // radius of its back face, and at least the collision radius from the mapped front face.
    EXPECT_GT(c.centre_W.x(), kFront + config.safe.collision_radius_m - 0.1) << c.centre_W.transpose();
    EXPECT_LE(c.centre_W.x(), kBack + checker.config().radius_m) << c.centre_W.transpose();
    EXPECT_LE(c.true_clearance_m, checker.config().radius_m);
    EXPECT_GE(c.believed_clearance_m, config.safe.collision_radius_m);
  }
  // A point inside the block, near its back face: the map says safe, the world says contact.
  const MapSafetyBox inside = measureMapSafety(store, checker, config, {kBack - 0.22, 0.0, 0.0});
  ASSERT_TRUE(inside.believed_clearance_m.has_value());
  EXPECT_GE(*inside.believed_clearance_m, config.safe.collision_radius_m);
  EXPECT_NEAR(inside.true_clearance_m, 0.22, 1e-6);
}

TEST_F(MapSafety, BlameNamesTheComponentWhoseBeamsFreeACell) {
  mapping::GmmStore store;
  ASSERT_EQ(store.insert(patch(1, kFront, true)), mapping::GmmStore::Status::kOk);
  ASSERT_EQ(store.insert(patch(2, 2.9, false)), mapping::GmmStore::Status::kOk);
  // A cell inside the block: only the no-return patch's beams pass it.
  const std::vector<CellBlame> inside = blameCell(store, config, {kBack - 0.25, 0.05, 0.05});
  ASSERT_EQ(inside.size(), 1U);
  EXPECT_EQ(inside[0].component.id, ComponentId::make(1, 1, 2));
  EXPECT_GT(inside[0].misses, 0);
  EXPECT_EQ(inside[0].hits, 0);
  // A cell between the sensor and the face: both patches' beams pass it, neither ends there.
  const std::vector<CellBlame> between = blameCell(store, config, {0.05, 0.05, 0.05});
  ASSERT_EQ(between.size(), 2U);
  for (const CellBlame& b : between) EXPECT_EQ(b.hits, 0);
}

TEST_F(MapSafety, TheFenceAndTheBoxMarginBoundWhatIsCounted) {
  mapping::GmmStore store;
  ASSERT_EQ(store.insert(patch(1, kFront, true)), mapping::GmmStore::Status::kOk);
  const long long all = measureMapSafety(store, checker, config, centre).counted;
  EXPECT_EQ(all, 28LL * 28 * 28);  // 40 cells less 6 (0.6 m) on each side
  config.fence_min_m = Eigen::Vector3d(-5.0, -5.0, -5.0);
  config.fence_max_m = Eigen::Vector3d(5.0, 5.0, 0.0);  // the upper half is outside
  EXPECT_EQ(measureMapSafety(store, checker, config, centre).counted, 28LL * 28 * 14);
  const std::vector<Eigen::Vector3d> tiles = tileFence(config);
  EXPECT_EQ(tiles.size(), 4U * 4U * 2U);  // 10 m / 2.8 m interiors: 4 per horizontal axis, 2 for 5 m
}

}  // namespace
}  // namespace murmur::testing
