#include <numbers>

#include <gtest/gtest.h>

#include "robot_agent/mapping/update/novelty_filter.h"
#include "tests/robot_agent/mapping/update/synthetic_frame.h"

namespace murmur::mapping {
namespace {

OccupancyGrid::Config roomGridConfig() {
  OccupancyGrid::Config c;
  c.size_x_cells = 96;
  c.size_y_cells = 80;
  c.size_z_cells = 40;
  return c;
}

double fraction(const NoveltyFilter::Result& r, const test::Frame& f) {
  return static_cast<double>(r.novel.size()) / static_cast<double>(f.ends_W.size());
}

TEST(NoveltyFilter, SameFrameTwiceIsNotNovelANewAreaIs) {
  constexpr double kMinNovelFirst = 0.95;   // a frame into an empty map
  constexpr double kMaxNovelRepeat = 0.05;  // the same frame again
  constexpr double kMinNovelNewArea = 0.90;  // turned around: mostly unseen
  const test::Room room;
  const Eigen::Vector3f origin(0.013F, 0.027F, 1.531F);  // off the cell lattice
  const test::Frame f = test::renderFrame(room, origin, 0.0F);
  OccupancyGrid grid(roomGridConfig(), origin);
  const NoveltyFilter filter;
  const auto first = filter.evaluate(grid, f.batch());
  EXPECT_GE(fraction(first, f), kMinNovelFirst);
  grid.integrate(f.batch());
  const auto repeat = filter.evaluate(grid, f.batch());
  EXPECT_LE(fraction(repeat, f), kMaxNovelRepeat);
  EXPECT_LT(repeat.total_bits, 0.1 * first.total_bits);
  const test::Frame back = test::renderFrame(room, origin, std::numbers::pi_v<float>);
  const auto turned = filter.evaluate(grid, back.batch());
  EXPECT_GE(fraction(turned, back), kMinNovelNewArea);
  RecordProperty("novel_first", std::to_string(fraction(first, f)));
  RecordProperty("novel_repeat", std::to_string(fraction(repeat, f)));
  RecordProperty("novel_turned", std::to_string(fraction(turned, back)));
  ASSERT_EQ(first.novel.size(), first.free_space.size());
}

// The one-walk path of the pipeline (OccupancyGrid::integrateWithChanges + select) against the
// two-walk reference (evaluate on the pre-frame grid, then integrate): the same novel points,
// free-space flags and total bits, and the same cells after every frame, bit for bit. Frames from
// several places and headings, some repeated, a 3 m sensor (no-return beams) among them, on a
// grid that slides, so cells are hit, freed, clamped and contradicted within and across frames.
TEST(NoveltyFilter, OneWalkEqualsNoveltyThenIntegrate) {
  const test::Room room;
  const NoveltyFilter filter;
  const Eigen::Vector3f start(0.013F, 0.027F, 1.531F);
  OccupancyGrid two_walks(roomGridConfig(), start);
  OccupancyGrid one_walk(roomGridConfig(), start);
  std::vector<BeamEntropyChange> changes;
  std::size_t novel_total = 0;
  for (int k = 0; k < 10; ++k) {
    const Eigen::Vector3f origin = start + Eigen::Vector3f(0.31F * static_cast<float>(k % 4), -0.17F * static_cast<float>(k % 3), 0.0F);
    const float yaw = 0.7F * static_cast<float>(k / 2);  // each heading twice: the repeat is mostly not novel
    const test::Frame f = test::renderFrame(room, origin, yaw, 80, 60, k % 3 == 2 ? 3.0F : 5.0F);
    two_walks.moveTo(origin);
    one_walk.moveTo(origin);
    const NoveltyFilter::Result expected = filter.evaluate(two_walks, f.batch());
    two_walks.integrate(f.batch());
    one_walk.integrateWithChanges(f.batch(), changes);
    const NoveltyFilter::Result got = filter.select(changes);
    ASSERT_EQ(changes.size(), f.ends_W.size());
    EXPECT_EQ(got.novel, expected.novel) << "frame " << k;
    EXPECT_EQ(got.free_space, expected.free_space) << "frame " << k;
    EXPECT_EQ(got.total_bits, expected.total_bits) << "frame " << k;
    novel_total += got.novel.size();
    const geometry::CellBox& b = two_walks.box();
    ASSERT_EQ(b.min, one_walk.box().min);
    std::size_t differing = 0;
    for (int z = b.min.z(); z < b.max.z(); ++z)
      for (int y = b.min.y(); y < b.max.y(); ++y)
        for (int x = b.min.x(); x < b.max.x(); ++x)
          differing += two_walks.rawLogOdds({x, y, z}) != one_walk.rawLogOdds({x, y, z}) ? 1 : 0;
    EXPECT_EQ(differing, 0U) << "frame " << k;
  }
  EXPECT_GT(novel_total, 0U);
  EXPECT_GT(one_walk.observedCellCount(), 0);
}

TEST(NoveltyFilter, EntropyChangeOfOneBeamIsTheSumOverItsCells) {
  OccupancyGrid grid(roomGridConfig(), Eigen::Vector3f::Zero());
  const Eigen::Vector3f o(0.05F, 0.05F, 0.05F);
  const Eigen::Vector3f e(1.05F, 0.05F, 0.05F);  // 11 cells: 10 free, 1 hit
  const BeamEntropyChange c = grid.beamEntropyChange(o, e, true);
  const auto h = [](double l) {
    const double p = 1.0 / (1.0 + std::exp(-l));
    return -(p * std::log2(p) + (1 - p) * std::log2(1 - p));
  };
  EXPECT_NEAR(c.free_space_bits, 10 * (1.0 - h(-0.4)), 1e-4);
  EXPECT_NEAR(c.total_bits, 10 * (1.0 - h(-0.4)) + (1.0 - h(0.85)), 1e-4);
  const BeamEntropyChange free_only = grid.beamEntropyChange(o, e, false);
  EXPECT_NEAR(free_only.total_bits, free_only.free_space_bits, 1e-6);
  EXPECT_NEAR(free_only.total_bits, 11 * (1.0 - h(-0.4)), 1e-4);
}

}  // namespace
}  // namespace murmur::mapping
