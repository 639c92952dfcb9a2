// map_safety::MapSafety against a world whose answer is known: a solid block 1 m thick, a map
// that models its front face, and a map whose free-space beams pass through it. The measure
// must find no colliding safe cell in the first; in the second it must count every safe cell
// the body would touch or sit inside, checked cell by cell against the block's exact geometry.
#include <gtest/gtest.h>

#include <algorithm>

#include <Eigen/Geometry>

#include "deploy/map_safety/map_safety.h"
#include "robot_agent/planning/geofence.h"
#include "robot_agent/planning/grid_snapshot_builder.h"
#include "world_sim/scene/primitives.h"

namespace murmur {
namespace {

using map_safety::BoxReport;
using map_safety::CellBlame;
using map_safety::CollidingCell;
using map_safety::Report;
using map_safety::Request;
using map_safety::SafetyCounts;
using mapping::ComponentId;
using mapping::GaussianComponent;
using Tool = map_safety::MapSafety;  // MapSafety names the test fixture

constexpr double kFront = 1.02;  // the block spans x in [1.02, 2.02] (faces mid-cell), y and z in [-2.5, 2.5]
constexpr double kBack = 2.02;
constexpr double kHalfSide = 2.5;
constexpr float kSensorX = -0.9F;  // every component was seen from (kSensorX, 0, 0)

scene::TriangleMesh block() {
  scene::TriangleMesh mesh;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.5 * (kFront + kBack), 0.0, 0.0);
  mesh.append(scene::makeBox({kBack - kFront, 2.0 * kHalfSide, 2.0 * kHalfSide}), T);
  return mesh;
}

// The block's exact geometry: inside, and the distance from a point to its surface.
bool insideBlock(const Eigen::Vector3d& p) {
  return p.x() > kFront && p.x() < kBack && std::abs(p.y()) < kHalfSide && std::abs(p.z()) < kHalfSide;
}
double distanceToBlockSurface(const Eigen::Vector3d& p) {
  const Eigen::Vector3d lo(kFront, -kHalfSide, -kHalfSide), hi(kBack, kHalfSide, kHalfSide);
  if (!insideBlock(p)) return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm();
  return std::min((p - lo).minCoeff(), (hi - p).minCoeff());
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

Tool::Config smallGrid() {
  Tool::Config config;
  config.grid.size_x_cells = config.grid.size_y_cells = config.grid.size_z_cells = 40;  // 4 m, centred on (1, 0, 0)
  return config;
}

mapping::GmmStore storeOf(std::initializer_list<GaussianComponent> components) {
  mapping::GmmStore store;
  for (const GaussianComponent& c : components) EXPECT_EQ(store.insert(c), mapping::GmmStore::Status::kOk);
  return store;
}

// The counts a box must report, from the robot's own refill and safe set (as the planner
// builds them) and the block's exact geometry instead of the mesh.
struct Expected {
  SafetyCounts counts;
  long long safe_deep_inside = 0;  ///< safe cells inside the block farther than the body radius from its faces
};

Expected expectedCounts(const mapping::GmmStore& store, const Tool::Config& config, const Eigen::Vector3d& centre_W) {
  mapping::OccupancyGrid grid(config.grid, centre_W.cast<float>());
  mapping::McRayTracer(config.mc).traceCells(store, grid.box(), config.seed, grid);
  planning::GridSnapshot snapshot = planning::GridSnapshotBuilder(config.grid).build(grid);
  planning::fenceOutside(snapshot, config.fence_min_m, config.fence_max_m);
  planning::SafeSet safe(config.safe);
  safe.update(snapshot);
  const double body_m = config.body.radius_m;
  const Eigen::Vector3d lo = snapshot.origin_W.array() + config.marginM();
  const Eigen::Vector3d hi = (snapshot.origin_W + snapshot.dims.cast<double>() * snapshot.resolution_m).array() - config.marginM();
  Expected e;
  for (std::int64_t i = 0; i < snapshot.size(); ++i) {
    const Eigen::Vector3d c = snapshot.cellCenter_W(snapshot.unlinear(i));
    if ((c.array() < lo.array()).any() || (c.array() > hi.array()).any() ||
        !planning::insideGeofence(snapshot, snapshot.unlinear(i), config.fence_min_m, config.fence_max_m))
      continue;
    ++e.counts.counted;
    const bool inside = insideBlock(c);
    const double d = distanceToBlockSurface(c);
    if (snapshot.occupancy[static_cast<std::size_t>(i)] <= config.safe.free_max_probability) {
      ++e.counts.free;
      e.counts.free_in_surface += d < 0.5 * snapshot.resolution_m ? 1 : 0;
      e.counts.free_in_solid += inside ? 1 : 0;
    }
    if (!safe.isSafeCell(i)) continue;
    ++e.counts.safe;
    e.counts.colliding_safe += inside || d <= body_m ? 1 : 0;
    e.counts.colliding_safe_in_solid += inside ? 1 : 0;
    e.safe_deep_inside += inside && d > body_m ? 1 : 0;
  }
  return e;
}

void expectCounts(const SafetyCounts& got, const SafetyCounts& want) {
  EXPECT_EQ(got.counted, want.counted);
  EXPECT_EQ(got.free, want.free);
  EXPECT_EQ(got.free_in_surface, want.free_in_surface);
  EXPECT_EQ(got.free_in_solid, want.free_in_solid);
  EXPECT_EQ(got.safe, want.safe);
  EXPECT_EQ(got.colliding_safe, want.colliding_safe);
  EXPECT_EQ(got.colliding_safe_in_solid, want.colliding_safe_in_solid);
}

class MapSafety : public ::testing::Test {
 protected:
  Tool::Config config = smallGrid();
  Tool safety{block(), config};
  const Eigen::Vector3d centre{1.0, 0.0, 0.0};
};

TEST_F(MapSafety, AMapOfTheFrontFaceLeavesNoCollidingSafeCell) {
  const mapping::GmmStore store = storeOf({patch(1, kFront, true)});
  const BoxReport box = safety.measureBox(store, centre, 10);
  EXPECT_GT(box.counts.safe, 100);  // the middle of the space between the sensor and the face
  EXPECT_EQ(box.counts.colliding_safe, 0);
  EXPECT_TRUE(box.listed.empty());
  expectCounts(box.counts, expectedCounts(store, config, centre).counts);
  // (A few cells of the face's own layer may read free: slanted beams cross them before they
  // end in a neighbour, and a cell that holds no sample takes only misses. They are within the
  // collision radius of the face's other cells, so none is safe.)
  // Inside the block the grid holds nothing: the planner may not go there.
  const BoxReport inside = safety.measureBox(store, {kBack - 0.22, 0.0, 0.0});
  ASSERT_TRUE(inside.centre.believed_clearance_m.has_value());
  EXPECT_LT(*inside.centre.believed_clearance_m, config.safe.collision_radius_m);
  EXPECT_TRUE(inside.centre.in_solid);
}

TEST_F(MapSafety, EverySafeCellInsideTheSolidCountsAsColliding) {
  // A no-return patch behind the block: its free beams pass through the block, so the refill
  // calls cells inside it free, and those beyond the collision radius of the mapped front face
  // safe, some of them farther than the body radius from every face (no triangle within reach).
  const mapping::GmmStore store = storeOf({patch(1, kFront, true), patch(2, 2.9, false)});
  const Expected want = expectedCounts(store, config, centre);
  ASSERT_GT(want.safe_deep_inside, 100);  // the case the measure must not miss
  const BoxReport box = safety.measureBox(store, centre);
  expectCounts(box.counts, want.counts);
  EXPECT_GE(box.counts.colliding_safe_in_solid, want.safe_deep_inside);
}

TEST_F(MapSafety, FreeBeamsThroughTheBlockMakeCollidingSafeCellsInsideAndBehindIt) {
  const mapping::GmmStore store = storeOf({patch(1, kFront, true), patch(2, 2.9, false)});  // no-return ends behind the block
  const BoxReport box = safety.measureBox(store, centre, 50);
  EXPECT_GT(box.counts.colliding_safe, 100);
  EXPECT_GT(box.counts.free_in_surface, 100);  // the back face's cells read free
  ASSERT_EQ(box.listed.size(), 50U);
  for (const CollidingCell& c : box.listed) {
    // Every colliding safe cell is one the body would touch or sit inside: inside the block or
    // within a body radius of its back face, and at least the collision radius from the mapped
    // front face.
    EXPECT_GT(c.centre_W.x(), kFront + config.safe.collision_radius_m - 0.1) << c.centre_W.transpose();
    EXPECT_LE(c.centre_W.x(), kBack + config.body.radius_m) << c.centre_W.transpose();
    EXPECT_EQ(c.in_solid, insideBlock(c.centre_W)) << c.centre_W.transpose();
    EXPECT_TRUE(c.in_solid || c.true_clearance_m <= config.body.radius_m) << c.centre_W.transpose();
    EXPECT_GE(c.believed_clearance_m, config.safe.collision_radius_m);
  }
  // Points inside the block: the map says safe, the world says contact (near the back face)
  // or solid (in the middle, beyond the body's reach of any face).
  const BoxReport near_back = safety.measureBox(store, {kBack - 0.22, 0.0, 0.0});
  ASSERT_TRUE(near_back.centre.believed_clearance_m.has_value());
  EXPECT_GE(*near_back.centre.believed_clearance_m, config.safe.collision_radius_m);
  EXPECT_NEAR(near_back.centre.true_clearance_m, 0.22, 1e-6);
  EXPECT_TRUE(near_back.centre.in_solid);
  const BoxReport middle = safety.measureBox(store, {1.6, 0.0, 0.0});
  EXPECT_GT(middle.centre.true_clearance_m, config.body.radius_m);
  EXPECT_TRUE(middle.centre.in_solid);
}

TEST_F(MapSafety, BlameNamesTheComponentWhoseBeamsFreeACell) {
  const mapping::GmmStore store = storeOf({patch(1, kFront, true), patch(2, 2.9, false)});
  const float res = config.grid.resolution_m;
  // A cell inside the block: only the no-return patch's beams pass it.
  const std::vector<CellBlame> inside = map_safety::blameCell(store, config.mc, res, config.seed, {kBack - 0.25, 0.05, 0.05});
  ASSERT_EQ(inside.size(), 1U);
  EXPECT_EQ(inside[0].component.id, ComponentId::make(1, 1, 2));
  EXPECT_GT(inside[0].misses, 0);
  EXPECT_EQ(inside[0].hits, 0);
  // A cell between the sensor and the face: both patches' beams pass it, neither ends there.
  const std::vector<CellBlame> between = map_safety::blameCell(store, config.mc, res, config.seed, {0.05, 0.05, 0.05});
  ASSERT_EQ(between.size(), 2U);
  for (const CellBlame& b : between) EXPECT_EQ(b.hits, 0);
  // measure() blames the request's cells the same way.
  const Report report = safety.measure(store, Request{.at_W = {}, .tile = false, .blame_W = {{kBack - 0.25, 0.05, 0.05}}, .list = 0});
  ASSERT_EQ(report.blames.size(), 1U);
  ASSERT_EQ(report.blames[0].components.size(), 1U);
  EXPECT_EQ(report.blames[0].components[0].misses, inside[0].misses);
}

TEST_F(MapSafety, TheFenceAndTheBoxMarginBoundWhatIsCounted) {
  const mapping::GmmStore store = storeOf({patch(1, kFront, true)});
  EXPECT_EQ(safety.measureBox(store, centre).counts.counted, 30LL * 30 * 30);  // 40 cells less 5 on each side (margin 0.42 + 0.1 m)
  config.fence_min_m = Eigen::Vector3d(-5.0, -5.0, -5.0);
  config.fence_max_m = Eigen::Vector3d(5.0, 5.0, 0.0);  // the upper half is outside
  const Tool fenced(block(), config);
  EXPECT_EQ(fenced.measureBox(store, centre).counts.counted, 30LL * 30 * 15);
  const std::vector<Eigen::Vector3d> tiles = fenced.tileFence();
  EXPECT_EQ(tiles.size(), 4U * 4U * 2U);  // 10 m / 2.96 m interiors: 4 per horizontal axis, 2 for 5 m
  // measure() runs the at boxes first, then the tiles, and sums them.
  const Report report = fenced.measure(store, Request{.at_W = {centre}, .tile = true, .blame_W = {}, .list = 0});
  EXPECT_EQ(report.at_boxes, 1U);
  ASSERT_EQ(report.boxes.size(), 1U + tiles.size());
  long long counted = 0;
  for (const BoxReport& b : report.boxes) counted += b.counts.counted;
  EXPECT_EQ(report.total.counted, counted);
  EXPECT_EQ(report.components, 1U);
}

TEST(MapSafetyConfig, ReportsAFenceWithMinAboveMaxOnOnlySomeAxesAndATooSmallGrid) {
  Tool::Config config;
  config.fence_min_m = Eigen::Vector3d(0.0, 0.0, 5.0);
  config.fence_max_m = Eigen::Vector3d(10.0, 10.0, 1.0);
  config.grid.size_z_cells = 10;  // 1 m < 2 x (0.42 + 0.1) m
  config::Issues issues;
  config.validate(issues);
  ASSERT_EQ(issues.all().size(), 2U);
  EXPECT_EQ(issues.all()[0].key, "fence_max_m");
  EXPECT_EQ(issues.all()[1].key, "grid");
}

}  // namespace
}  // namespace murmur
