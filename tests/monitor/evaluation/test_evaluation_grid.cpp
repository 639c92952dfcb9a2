#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "monitor/evaluation/evaluation_grid.h"
#include "monitor/evaluation/grid_file.h"
#include "monitor/evaluation/top_down_view.h"
#include "world_sim/render/depth_renderer.h"
#include "world_sim/scene/primitives.h"

namespace murmur::monitor {
namespace {

constexpr double kResM = 0.1;
// Walls in the middle of cells, so a wall never sits on a cell boundary.
const Eigen::Vector3d kRoomLo(-3.05, -2.05, -0.05), kRoomHi(2.95, 1.95, 2.95);
constexpr double kSumTolBits = 1e-6;         // running sum against a from-scratch sum (double rounding)
constexpr double kObservedShare = 0.85;      // interior bits removed after a full turn at two heights
constexpr double kRepeatShare = 0.01;        // the same frame again changes the reduction by at most this share

scene::TriangleMesh roomMesh() {
  scene::TriangleMesh mesh = scene::makeBox(kRoomHi - kRoomLo);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = 0.5 * (kRoomLo + kRoomHi);
  mesh.transform(T);
  return mesh;
}

Eigen::AlignedBox3d roomBox() { return {kRoomLo, kRoomHi}; }

/// Cells lying entirely inside the room's walls (cell k spans [k res, (k + 1) res] per axis).
std::size_t interiorCellCount() {
  std::size_t n = 1;
  for (int a = 0; a < 3; ++a) {
    const int first = static_cast<int>(std::ceil(kRoomLo[a] / kResM - 1e-9));
    const int last = static_cast<int>(std::floor(kRoomHi[a] / kResM + 1e-9)) - 1;
    n *= static_cast<std::size_t>(last - first + 1);
  }
  return n;
}

struct RenderedFrame {
  render::CameraModel camera;
  Eigen::Isometry3d T_W_C;
  std::vector<std::uint16_t> depth_mm;

  sensor::DepthImage view() const { return {camera, depth_mm, T_W_C}; }
};

/// A full turn (12 yaws) at heights 0.9 m and 2.0 m from the room's centre, 80x60, 90 deg FOV.
std::vector<RenderedFrame> turningFrames() {
  const render::DepthRenderer renderer(roomMesh(), render::DepthRenderer::Config{});
  const render::CameraModel camera = render::CameraModel::fromFov(80, 60, M_PI / 2.0, 10.0);
  std::vector<RenderedFrame> frames;
  for (const double z : {0.9, 2.0}) {
    for (int k = 0; k < 12; ++k) {
      RenderedFrame f{camera, render::bodyPose({-0.05, -0.05, z}, k * M_PI / 6.0) * camera.T_B_C, {}};
      f.depth_mm.resize(camera.pixelCount());
      renderer.render(camera, f.T_W_C, f.depth_mm);
      frames.push_back(std::move(f));
    }
  }
  return frames;
}

const std::vector<RenderedFrame>& frames() {
  static const std::vector<RenderedFrame> all = turningFrames();
  return all;
}

EvaluationGrid::Config strideOne() {
  EvaluationGrid::Config c;
  c.resolution_m = kResM;
  c.pixel_stride = 1;
  return c;
}

/// Oracle: entropy summed cell by cell over the cells of the cell-aligned box b (default: the grid's).
double entropyByCells(const EvaluationGrid& grid, std::optional<Eigen::AlignedBox3d> region = std::nullopt) {
  const octomap::OcTree& tree = grid.tree();
  const Eigen::AlignedBox3d& b = region ? *region : grid.cellBounds_W();
  const double h = 0.5 * kResM;
  double bits = 0.0;
  for (double x = b.min().x() + h; x < b.max().x(); x += kResM) {
    for (double y = b.min().y() + h; y < b.max().y(); y += kResM) {
      for (double z = b.min().z() + h; z < b.max().z(); z += kResM) {
        const octomap::OcTreeNode* node = tree.search(x, y, z);
        bits += node != nullptr ? grid.cellEntropyBits(node->getLogOdds()) : 1.0;
      }
    }
  }
  return bits;
}

TEST(EvaluationGrid, StartsAtOneBitPerBoxCell) {
  const EvaluationGrid grid(roomBox(), strideOne());
  EXPECT_EQ(grid.cellCount(), 61u * 41u * 31u);
  EXPECT_DOUBLE_EQ(grid.entropyBits(), static_cast<double>(grid.cellCount()));
  EXPECT_DOUBLE_EQ(grid.entropyReductionBits(), 0.0);
  EXPECT_DOUBLE_EQ(grid.entropyBitsByLeafScan(), grid.entropyBits());
}

TEST(EvaluationGrid, TurningInTheRoomApproachesTheInteriorCellCount) {
  EvaluationGrid grid(roomBox(), strideOne());
  const double interior_bits = static_cast<double>(interiorCellCount());
  for (const RenderedFrame& f : frames()) {
    const FrameIntegrationStats stats = grid.integrate(f.view());
    EXPECT_EQ(stats.beams, f.camera.pixelCount());
    EXPECT_EQ(stats.outside_beams, 0u);
    EXPECT_LE(grid.entropyReductionBits(), static_cast<double>(grid.cellCount()));
    EXPECT_GE(grid.entropyBits(), 0.0);
  }
  EXPECT_GE(grid.entropyReductionBits(), kObservedShare * interior_bits)
      << "interior " << interior_bits << " box " << grid.cellCount();
  // The interior cells alone (walls excluded) have lost most of their bit too.
  const Eigen::AlignedBox3d interior(Eigen::Vector3d(-3.0, -2.0, 0.0), Eigen::Vector3d(2.9, 1.9, 2.9));
  const double interior_reduction_bits = interior_bits - entropyByCells(grid, interior);
  RecordProperty("interior_reduction_share", std::to_string(interior_reduction_bits / interior_bits));
  EXPECT_GE(interior_reduction_bits, kObservedShare * interior_bits);
  EXPECT_NEAR(grid.entropyBitsByLeafScan(), grid.entropyBits(), kSumTolBits * grid.cellCount());
  EXPECT_NEAR(entropyByCells(grid), grid.entropyBits(), kSumTolBits * grid.cellCount());
}

TEST(EvaluationGrid, NoCellOutsideTheBoxIsEverCreated) {
  EvaluationGrid grid(roomBox(), strideOne());
  for (const RenderedFrame& f : frames()) grid.integrate(f.view());
  const Eigen::AlignedBox3d& b = grid.cellBounds_W();
  for (auto it = grid.tree().begin_leafs(), end = grid.tree().end_leafs(); it != end; ++it) {
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    ASSERT_TRUE(b.contains(c)) << c.transpose();
  }
  EXPECT_LE(grid.knownCellCount(), grid.cellCount());
}

TEST(EvaluationGrid, BeamsOutsideTheBoxChangeNothing) {
  EvaluationGrid grid(roomBox(), strideOne());
  // The camera 5 m beyond the +x wall looking further out (+x), all beams hitting at 3 m.
  RenderedFrame f{render::CameraModel::fromFov(40, 30, M_PI / 2.0, 10.0), {}, {}};
  f.T_W_C = render::bodyPose({8.0, 0.0, 1.0}, 0.0) * f.camera.T_B_C;
  f.depth_mm.assign(f.camera.pixelCount(), 3000);
  const FrameIntegrationStats stats = grid.integrate(f.view());
  EXPECT_EQ(stats.outside_beams, stats.beams);
  EXPECT_EQ(stats.updated_cells, 0u);
  EXPECT_DOUBLE_EQ(grid.entropyReductionBits(), 0.0);
  EXPECT_EQ(grid.tree().size(), 0u);
}

TEST(EvaluationGrid, BeamsEndingOutsideTheBoxOnlyClearTheirPartInside) {
  EvaluationGrid grid(roomBox(), strideOne());
  // One beam along +x from x = 2.05 inside the box to a hit at x = 5.05 outside it (mid-cell start:
  // OctoMap's ray traversal may drop a cell when a ray starts exactly on a cell boundary).
  const std::vector<std::uint16_t> depth{3000};
  sensor::DepthImage f;
  f.camera = sensor::PinholeCamera{1, 1, 1.0, 1.0, 0.5, 0.5, 10.0};
  f.depth_mm = depth;
  f.T_W_C = render::bodyPose({2.05, 0.05, 1.05}, 0.0) * render::forwardCameraMount(Eigen::Vector3d::Zero(), 0.0);
  const FrameIntegrationStats stats = grid.integrate(f);
  EXPECT_EQ(stats.hit_beams, 0u);
  EXPECT_EQ(stats.free_beams, 1u);
  // Cells from x in [2.0, 2.1] up to the last box cell [2.9, 3.0]: 10 cells, all free.
  EXPECT_EQ(stats.updated_cells, 10u);
  for (auto it = grid.tree().begin_leafs(), end = grid.tree().end_leafs(); it != end; ++it) {
    EXPECT_FALSE(grid.tree().isNodeOccupied(*it));
  }
}

TEST(EvaluationGrid, NoReturnBeamsClearUpToMaxRangeOnlyWhenEnabled) {
  const std::vector<std::uint16_t> depth{0};
  sensor::DepthImage f;
  f.camera = sensor::PinholeCamera{1, 1, 1.0, 1.0, 0.5, 0.5, 1.0};
  f.depth_mm = depth;
  f.T_W_C = render::bodyPose({-1.95, 0.05, 1.05}, 0.0) * render::forwardCameraMount(Eigen::Vector3d::Zero(), 0.0);
  EvaluationGrid::Config c = strideOne();
  EvaluationGrid with(roomBox(), c);
  const FrameIntegrationStats stats = with.integrate(f);
  // From x = -1.95 to -0.95: the cells [-2.0, -1.9] ... [-1.1, -1.0]; OctoMap leaves out the end cell.
  EXPECT_EQ(stats.updated_cells, 10u);
  EXPECT_NEAR(with.entropyReductionBits(), 10.0, kSumTolBits);
  c.integrate_no_return = false;
  EvaluationGrid without(roomBox(), c);
  EXPECT_EQ(without.integrate(f).updated_cells, 0u);
  EXPECT_DOUBLE_EQ(without.entropyReductionBits(), 0.0);
}

TEST(EvaluationGrid, TheSameFrameTwiceChangesTheReductionByLittle) {
  EvaluationGrid grid(roomBox(), strideOne());
  grid.integrate(frames()[3].view());
  const double once = grid.entropyReductionBits();
  ASSERT_GT(once, 0.0);
  grid.integrate(frames()[3].view());
  EXPECT_NEAR(grid.entropyReductionBits(), once, kRepeatShare * once);
}

TEST(EvaluationGrid, StrideSubsamplesBeams) {
  EvaluationGrid::Config c = strideOne();
  c.pixel_stride = 4;
  EvaluationGrid grid(roomBox(), c);
  const FrameIntegrationStats stats = grid.integrate(frames()[0].view());
  EXPECT_EQ(stats.beams, (80u / 4u) * (60u / 4u));
  EXPECT_GT(grid.entropyReductionBits(), 0.0);
}

TEST(EvaluationGrid, BadFrameIsIgnored) {
  EvaluationGrid grid(roomBox(), strideOne());
  sensor::DepthImage f = frames()[0].view();
  f.depth_mm = f.depth_mm.subspan(1);
  EXPECT_EQ(grid.integrate(f).beams, 0u);
  EXPECT_DOUBLE_EQ(grid.entropyReductionBits(), 0.0);
}

TEST(EvaluationGrid, ClampedCellsCountAsTheirBinaryEntropyWhenConfigured) {
  EvaluationGrid::Config c = strideOne();
  c.clamped_cells_certain = false;
  EvaluationGrid grid(roomBox(), c);
  const float clamp_min_log = grid.tree().getClampingThresMinLog();
  EXPECT_NEAR(grid.cellEntropyBits(clamp_min_log), binaryEntropyBits(c.clamp_min), 1e-6);
  grid.integrate(frames()[0].view());
  EXPECT_NEAR(grid.entropyBitsByLeafScan(), grid.entropyBits(), kSumTolBits * grid.cellCount());
  EXPECT_DOUBLE_EQ(binaryEntropyBits(0.5), 1.0);
}

TEST(EvaluationGrid, ConfigValidation) {
  murmur::config::Issues ok;
  EvaluationGrid::Config{}.validate(ok);
  EXPECT_TRUE(ok.empty());
  EvaluationGrid::Config bad;
  bad.resolution_m = 0.0;
  bad.pixel_stride = 0;
  bad.prob_hit = 0.4;
  murmur::config::Issues issues;
  bad.validate(issues);
  ASSERT_EQ(issues.all().size(), 3u);
  EXPECT_EQ(issues.all()[0].key, "resolution_m");
}

using Leaf = std::tuple<int, int, int, unsigned, float>;  // key x, y, z, depth, log-odds

/// Leaves of a tree in the tree's iteration order.
std::vector<Leaf> leavesOf(const octomap::OcTree& tree) {
  std::vector<Leaf> out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey k = it.getKey();
    out.emplace_back(k[0], k[1], k[2], it.getDepth(), it->getLogOdds());
  }
  return out;
}

// The tree built from the dense mirror when read equals the tree updated cell by cell per frame
// (OctoMap's updateNode, the reference path): the same leaves with the same log-odds bit for bit,
// the same .bt bytes and the same running entropy, with reads in between (incremental syncs), for
// the decisive default sensor model and for OctoMap's default one (cells moving between clamps).
TEST(EvaluationGrid, TreeFromTheMirrorEqualsTheLiveTree) {
  for (const bool decisive : {true, false}) {
    EvaluationGrid::Config c = strideOne();
    if (!decisive) {
      c.prob_hit = 0.7;
      c.prob_miss = 0.4;
      c.clamped_cells_certain = false;
    }
    EvaluationGrid::Config live_config = c;
    live_config.live_tree = true;
    c.live_tree = false;
    EvaluationGrid live(roomBox(), live_config);
    EvaluationGrid mirror(roomBox(), c);
    for (int pass = 0; pass < 2; ++pass) {  // the second pass revisits every cell
      for (std::size_t i = 0; i < frames().size(); ++i) {
        live.integrate(frames()[i].view());
        mirror.integrate(frames()[i].view());
        if (i % 7 == 3) {
          ASSERT_EQ(leavesOf(mirror.tree()), leavesOf(live.tree())) << "frame " << i << " pass " << pass;
        }
      }
    }
    EXPECT_EQ(mirror.entropyBits(), live.entropyBits());
    EXPECT_EQ(leavesOf(mirror.tree()), leavesOf(live.tree()));
    EXPECT_EQ(mirror.tree().size(), live.tree().size());
    EXPECT_EQ(mirror.knownCellCount(), live.knownCellCount());
    EXPECT_EQ(mirror.toBinaryBt(), live.toBinaryBt());
    EXPECT_GT(mirror.knownCellCount(), 0u);
  }
}

TEST(EvaluationGrid, BtExportRoundTrips) {
  EvaluationGrid grid(roomBox(), strideOne());
  for (std::size_t i = 0; i < frames().size(); i += 4) grid.integrate(frames()[i].view());
  const std::string path =
      (std::filesystem::temp_directory_path() / ("murmur_eval_" + std::to_string(::getpid()) + ".bt")).string();
  ASSERT_EQ(writeGridBt(grid, path), GridFileStatus::kOk);
  octomap::OcTree read(0.1);
  ASSERT_TRUE(read.readBinary(path));
  std::filesystem::remove(path);
  EXPECT_DOUBLE_EQ(read.getResolution(), kResM);
  EXPECT_EQ(read.getNumLeafNodes(), grid.tree().getNumLeafNodes());
  std::size_t occupied = 0;
  std::size_t read_occupied = 0;
  for (auto it = grid.tree().begin_leafs(), end = grid.tree().end_leafs(); it != end; ++it) {
    occupied += grid.tree().isNodeOccupied(*it) ? 1 : 0;
  }
  for (auto it = read.begin_leafs(), end = read.end_leafs(); it != end; ++it) {
    read_occupied += read.isNodeOccupied(*it) ? 1 : 0;
  }
  EXPECT_GT(occupied, 0u);
  EXPECT_EQ(read_occupied, occupied);
  EXPECT_EQ(writeGridBt(grid, "/nonexistent_dir/x.bt"), GridFileStatus::kCannotOpen);
}

// From above, the room after a full turn: its four walls are obstacle pixels, the floor between
// them free (floor and ceiling are two cells of a mostly free column), nothing is left unknown
// inside; an empty grid is all unknown; coarser pixels keep the walls.
TEST(TopDownView, TheRoomReadsAsWallsAroundFreeFloor) {
  EvaluationGrid empty(roomBox(), strideOne());
  const TopDownView none = topDownView(empty);
  EXPECT_TRUE(std::all_of(none.cells.begin(), none.cells.end(), [](std::uint8_t c) { return c == TopDownView::kUnknown; }));

  EvaluationGrid grid(roomBox(), strideOne());
  for (const RenderedFrame& f : frames()) grid.integrate(f.view());
  const TopDownView view = topDownView(grid);
  const CellLattice lattice = grid.lattice();  // the room's walls run through the middle of its edge columns
  ASSERT_EQ(view.width, lattice.dims[0]);
  ASSERT_EQ(view.height, lattice.dims[1]);
  EXPECT_DOUBLE_EQ(view.pixel_m, kResM);
  EXPECT_LT((view.min_W - grid.cellBounds_W().min().head<2>()).norm(), 1e-9);
  int wall = 0, wall_obstacle = 0, inside = 0, inside_free = 0;
  for (int y = 0; y < view.height; ++y)
    for (int x = 0; x < view.width; ++x) {
      const bool on_wall = x == 0 || y == 0 || x == view.width - 1 || y == view.height - 1;
      const bool deep_inside = x >= 2 && y >= 2 && x < view.width - 2 && y < view.height - 2;
      if (on_wall) {
        ++wall;
        wall_obstacle += view.at(x, y) == TopDownView::kObstacle;
      } else if (deep_inside) {
        ++inside;
        inside_free += view.at(x, y) == TopDownView::kFree;
      }
    }
  EXPECT_GE(wall_obstacle, 0.9 * wall) << wall_obstacle << " of " << wall;
  EXPECT_GE(inside_free, 0.95 * inside) << inside_free << " of " << inside;
  EXPECT_EQ(view.encoded().size(), view.cells.size());
  EXPECT_EQ(view.encoded()[0], '0' + view.cells[0]);

  const TopDownView coarse = topDownView(grid, 20);  // 61 x 41 columns: 4 x 4 columns a pixel
  ASSERT_EQ(coarse.width, 16);
  ASSERT_EQ(coarse.height, 11);
  EXPECT_DOUBLE_EQ(coarse.pixel_m, 4 * kResM);
  for (int x = 0; x < coarse.width; ++x) EXPECT_EQ(coarse.at(x, 0), TopDownView::kObstacle) << x;
  EXPECT_EQ(coarse.at(8, 5), TopDownView::kFree);
}

}  // namespace
}  // namespace murmur::monitor
