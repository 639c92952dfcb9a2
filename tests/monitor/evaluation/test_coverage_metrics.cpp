// Coverage of the reachable volume: the evaluation grid's newly known cells against its tree, the
// incremental observed count against a brute-force recount after each frame, a late reachable set
// against an early one, and the times to levels against a hand-made series.
#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "monitor/evaluation/coverage_metrics.h"
#include "monitor/evaluation/evaluation_grid.h"
#include "tests/monitor/evaluation/reachable_oracle.h"
#include "world_sim/render/depth_renderer.h"

namespace murmur::monitor {
namespace {

constexpr double kTimeTolS = 1e-9;
constexpr double kVolumeTolM3 = 1e-9;
// A room with its walls in the middle of cells, and a pillar.
const Eigen::Vector3d kRoomLo(-3.05, -2.05, -0.05), kRoomHi(2.95, 1.95, 2.95);
const Eigen::Vector3d kSeed(-1.5, 0.5, 1.0);

scene::TriangleMesh roomWithPillar() {
  scene::TriangleMesh mesh;
  testing::addBox(mesh, kRoomLo, kRoomHi);
  testing::addBox(mesh, {0.4, -0.6, -0.05}, {1.2, 0.3, 2.95});
  return mesh;
}

struct Frame {
  render::CameraModel camera;
  Eigen::Isometry3d T_W_C;
  std::vector<std::uint16_t> depth_mm;

  sensor::DepthImage view() const { return {camera, depth_mm, T_W_C}; }
};

/// Six frames of a robot turning by 60 degrees at a time beside the pillar, 80x60, 90 deg FOV.
std::vector<Frame> turningFrames() {
  const render::DepthRenderer renderer(roomWithPillar(), render::DepthRenderer::Config{});
  const render::CameraModel camera = render::CameraModel::fromFov(80, 60, M_PI / 2.0, 10.0);
  std::vector<Frame> frames;
  for (int k = 0; k < 6; ++k) {
    Frame f{camera, render::bodyPose(kSeed, k * M_PI / 3.0) * camera.T_B_C, {}};
    f.depth_mm.resize(camera.pixelCount());
    renderer.render(camera, f.T_W_C, f.depth_mm);
    frames.push_back(std::move(f));
  }
  return frames;
}

EvaluationGrid::Config strideOne() {
  EvaluationGrid::Config c;
  c.pixel_stride = 1;
  return c;
}

ReachableVolume reachableInRoom(const EvaluationGrid& grid) {
  std::optional<ReachableVolume> v = ReachableVolume::compute(roomWithPillar(), grid.lattice(), grid.cellBounds_W(),
                                                              std::vector<Eigen::Vector3d>{kSeed}, ReachableVolume::Config{});
  EXPECT_TRUE(v);
  return std::move(*v);
}

/// Oracle: the reachable cells whose centre the OcTree holds a node for.
std::size_t observedByRecount(const EvaluationGrid& grid, const ReachableVolume& reachable) {
  const octomap::OcTree& tree = grid.tree();
  const CellLattice lattice = grid.lattice();
  std::size_t n = 0;
  for (std::size_t c = 0; c < lattice.cellCount(); ++c) {
    if (!reachable.contains(c)) continue;
    const auto [i, j, k] = lattice.cellOf(c);
    const Eigen::Vector3d p = lattice.centre_W(i, j, k);
    n += tree.search(p.x(), p.y(), p.z()) != nullptr ? 1 : 0;
  }
  return n;
}

TEST(EvaluationGrid, NewlyKnownCellsListEveryKnownCellOnce) {
  EvaluationGrid grid(Eigen::AlignedBox3d(kRoomLo, kRoomHi), strideOne());
  std::set<std::uint32_t> listed;
  std::size_t total = 0;
  for (const Frame& f : turningFrames()) {
    grid.integrate(f.view());
    for (const std::uint32_t c : grid.newlyKnownCells()) {
      listed.insert(c);
      ++total;
    }
  }
  EXPECT_EQ(total, listed.size()) << "a cell listed twice";
  EXPECT_EQ(listed.size(), grid.knownCellCount());
  for (const std::uint32_t c : listed) EXPECT_TRUE(grid.isKnown(c));
  // A bad frame lists nothing (not the last frame's cells again).
  grid.integrate(sensor::DepthImage{});
  EXPECT_TRUE(grid.newlyKnownCells().empty());
}

TEST(CoverageMetrics, ObservedCountEqualsABruteForceRecountAfterEveryFrame) {
  EvaluationGrid grid(Eigen::AlignedBox3d(kRoomLo, kRoomHi), strideOne());
  const ReachableVolume reachable = reachableInRoom(grid);
  ASSERT_GT(reachable.cellCount(), 0U);
  CoverageMetrics coverage;
  coverage.setReachable(reachable);
  double t = 0.0;
  for (const Frame& f : turningFrames()) {
    grid.integrate(f.view());
    coverage.addKnownCells(grid.newlyKnownCells());
    coverage.endBatch(t += 0.1);
    EXPECT_EQ(coverage.observedCells(), observedByRecount(grid, reachable));
  }
  EXPECT_GT(coverage.fraction(), 0.5);  // a full turn in the open part of a small room
  EXPECT_LE(coverage.fraction(), 1.0);
  EXPECT_NEAR(coverage.observed_m3(), static_cast<double>(coverage.observedCells()) * 1e-3, kVolumeTolM3);
}

TEST(CoverageMetrics, AReachableSetThatArrivesLateGivesTheSameSeries) {
  EvaluationGrid grid(Eigen::AlignedBox3d(kRoomLo, kRoomHi), strideOne());
  CoverageMetrics early, late;
  early.setReachable(reachableInRoom(grid));
  const std::vector<Frame> frames = turningFrames();
  for (std::size_t n = 0; n < frames.size(); ++n) {
    grid.integrate(frames[n].view());
    for (CoverageMetrics* m : {&early, &late}) m->addKnownCells(grid.newlyKnownCells());
    if (n % 2 == 1) {
      early.endBatch(0.2 * static_cast<double>(n));
      late.endBatch(0.2 * static_cast<double>(n));
    }
  }
  EXPECT_FALSE(late.ready());
  EXPECT_GT(late.heldCells(), 0U);
  EXPECT_FALSE(late.summary());
  late.setReachable(reachableInRoom(grid));
  EXPECT_EQ(late.heldCells(), 0U);
  ASSERT_EQ(late.samples().size(), early.samples().size());
  for (std::size_t i = 0; i < early.samples().size(); ++i) {
    EXPECT_DOUBLE_EQ(late.samples()[i].sim_s, early.samples()[i].sim_s);
    EXPECT_EQ(late.samples()[i].observed_cells, early.samples()[i].observed_cells);
  }
  EXPECT_EQ(late.observedCells(), early.observedCells());
  EXPECT_EQ(late.csv(), early.csv());
}

/// Every cell of a 10 x 10 x 10 lattice is reachable (no triangles, the region is the lattice).
ReachableVolume thousandCells() {
  const CellLattice lattice = testing::latticeOver(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(1.0)), 0.1);
  std::optional<ReachableVolume> v = ReachableVolume::compute(scene::TriangleMesh{}, lattice, Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(1.0)),
                                                              std::vector<Eigen::Vector3d>{{0.5, 0.5, 0.5}}, {});
  EXPECT_TRUE(v);
  EXPECT_EQ(v->cellCount(), 1000U);
  return std::move(*v);
}

TEST(CoverageMetrics, TimesToLevelsInterpolateBetweenSamples) {
  CoverageMetrics coverage(CoverageMetrics::Config{.levels = {0.5, 0.9, 1.0}});
  coverage.setReachable(thousandCells());
  // 30 new cells per second: 500 cells lie between 480 (t = 16) and 510 (t = 17).
  std::uint32_t next = 0;
  for (int t = 1; t <= 31; ++t) {
    std::vector<std::uint32_t> cells;
    for (int n = 0; n < 30 && next < 1000; ++n) cells.push_back(next++);
    coverage.addKnownCells(cells);
    coverage.endBatch(t);
  }
  EXPECT_NEAR(*coverage.timeToFraction(0.5), 16.0 + 20.0 / 30.0, kTimeTolS);
  EXPECT_NEAR(*coverage.timeToFraction(0.9), 30.0, kTimeTolS);  // 900 cells exactly at t = 30
  EXPECT_FALSE(coverage.timeToFraction(1.0));                     // 930 of 1000 at the end
  const std::optional<CoverageSummary> s = coverage.summary();
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->reachable_m3, 1.0, kVolumeTolM3);
  EXPECT_NEAR(s->observed_m3, 0.93, kVolumeTolM3);
  EXPECT_NEAR(s->reachable_fraction, 0.93, 1e-12);
  ASSERT_EQ(s->time_to_level.size(), 3U);
  EXPECT_FALSE(s->time_to_level[2].time_s);
  const std::string csv = coverage.csv();
  EXPECT_EQ(csv.rfind("time_s,reachable_m3,observed_m3,reachable_fraction\n1.000,1.000,0.030,0.030000\n", 0), 0U) << csv;
  // A batch stamped before the last one is taken at the last one's time.
  coverage.endBatch(3.0);
  EXPECT_DOUBLE_EQ(coverage.samples().back().sim_s, 31.0);
}

TEST(CoverageMetrics, ConfigValidation) {
  config::Issues issues;
  CoverageMetrics::Config{.levels = {0.0, 1.5}}.validate(issues);
  EXPECT_EQ(issues.all().size(), 2U);
  config::Issues fine;
  CoverageMetrics::Config{}.validate(fine);
  EXPECT_TRUE(fine.empty());
}

}  // namespace
}  // namespace murmur::monitor
