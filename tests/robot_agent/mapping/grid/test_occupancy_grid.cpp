#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "robot_agent/mapping/grid/occupancy_grid.h"
#include "common/geometry/voxel_traversal.h"

namespace murmur::mapping {
namespace {

int fixedPoint(float v) { return static_cast<int>(std::lround(v * OccupancyGrid::kLogOddsScale)); }

// Oracle: a plain dense box that copies its overlap into a fresh array on every move.
class CopyShiftGrid {
 public:
  CopyShiftGrid(const OccupancyGrid::Config& c, const geometry::CellBox& box)
      : c_(c), box_(box), cells_(static_cast<std::size_t>(box.volume()), 0) {}

  void shiftTo(const Eigen::Vector3i& new_min) {
    const geometry::CellBox nb{new_min, new_min + (box_.max - box_.min)};
    std::vector<std::int16_t> next(cells_.size(), 0);
    for (int z = nb.min.z(); z < nb.max.z(); ++z)
      for (int y = nb.min.y(); y < nb.max.y(); ++y)
        for (int x = nb.min.x(); x < nb.max.x(); ++x) {
          const Eigen::Vector3i g(x, y, z);
          if (box_.contains(g)) next[index(nb, g)] = cells_[index(box_, g)];
        }
    cells_.swap(next);
    box_ = nb;
  }
  void integrate(const Eigen::Vector3f& a, const Eigen::Vector3f& b, bool in_range, const geometry::CellBox& keep) {
    struct W {
      CopyShiftGrid* g;
      geometry::CellBox keep;
      int end_delta;
      void operator()(const geometry::CellStep<float>& step) {
        const Eigen::Vector3i cell(step.x, step.y, step.z);
        if (!keep.contains(cell)) return;
        std::int16_t& v = g->cells_[index(g->box_, cell)];
        const int s = v + (step.ends_here ? end_delta : fixedPoint(g->c_.miss_log_odds));
        v = static_cast<std::int16_t>(std::clamp(s, fixedPoint(g->c_.min_log_odds), fixedPoint(g->c_.max_log_odds)));
      }
    } w{this, keep, in_range ? fixedPoint(c_.hit_log_odds) : fixedPoint(c_.miss_log_odds)};
    geometry::traverseSegment(a, b, c_.resolution_m, box_, w);
  }
  std::int16_t at(const Eigen::Vector3i& g) const { return cells_[index(box_, g)]; }
  const geometry::CellBox& box() const { return box_; }

 private:
  static std::size_t index(const geometry::CellBox& b, const Eigen::Vector3i& g) {
    const Eigen::Vector3i l = g - b.min;
    const Eigen::Vector3i n = b.max - b.min;
    return (static_cast<std::size_t>(l.z()) * n.y() + l.y()) * n.x() + l.x();
  }
  OccupancyGrid::Config c_;
  geometry::CellBox box_;
  std::vector<std::int16_t> cells_;
};

OccupancyGrid::Config smallConfig() {
  OccupancyGrid::Config c;
  c.size_x_cells = 24;
  c.size_y_cells = 20;
  c.size_z_cells = 12;
  return c;
}

TEST(OccupancyGrid, CircularBufferMatchesCopyAndShiftOracle) {
  const OccupancyGrid::Config config = smallConfig();
  OccupancyGrid grid(config, Eigen::Vector3f(0.31F, -0.2F, 0.7F));
  CopyShiftGrid oracle(config, grid.box());
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> small_move(-3, 3);
  std::uniform_int_distribution<int> action(0, 9);
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  for (int step = 0; step < 600; ++step) {
    const int a = action(rng);
    if (a < 3) {
      Eigen::Vector3i delta(small_move(rng), small_move(rng), small_move(rng));
      if (a == 0 && step % 50 == 0) delta.x() += 30;  // now and then a jump beyond the box
      const Eigen::Vector3i new_min = grid.box().min + delta;
      const geometry::CellBox old_box = grid.box();
      const ExposedSlabs slabs = grid.shiftTo(new_min);
      oracle.shiftTo(new_min);
      // The slabs are disjoint and cover exactly B_new \ B_old.
      long long exposed = 0;
      for (int i = 0; i < slabs.count; ++i) exposed += slabs.boxes[static_cast<std::size_t>(i)].volume();
      const long long expected = grid.box().volume() - grid.box().intersect(old_box).volume();
      ASSERT_EQ(exposed, expected) << "step " << step;
    } else {
      const Eigen::Vector3f center = grid.cellCenter((grid.box().min + grid.box().max) / 2);
      const bool restricted = a == 9;
      geometry::CellBox keep = grid.box();
      if (restricted) {
        keep.min = grid.box().min + Eigen::Vector3i(3, 2, 1);
        keep.max = keep.min + Eigen::Vector3i(5, 20, 4);
      }
      for (int k = 0; k < 60; ++k) {
        const Eigen::Vector3f o = center + 0.3F * Eigen::Vector3f(u(rng), u(rng), u(rng));
        const Eigen::Vector3f e = center + Eigen::Vector3f(1.8F * u(rng), 1.5F * u(rng), 0.9F * u(rng));
        const bool in_range = u(rng) > -0.6F;
        if (restricted) grid.integrateBeam(o, e, in_range, keep);
        else grid.integrateBeam(o, e, in_range);
        oracle.integrate(o, e, in_range, keep);
      }
    }
    if (step % 20 == 0 || step == 599) {
      ASSERT_EQ(grid.box().min, oracle.box().min);
      long long observed = 0;
      const geometry::CellBox b = grid.box();
      for (int z = b.min.z(); z < b.max.z(); ++z)
        for (int y = b.min.y(); y < b.max.y(); ++y)
          for (int x = b.min.x(); x < b.max.x(); ++x) {
            const Eigen::Vector3i g(x, y, z);
            ASSERT_EQ(grid.rawLogOdds(g), oracle.at(g)) << "step " << step;
            observed += oracle.at(g) != 0;
          }
      ASSERT_EQ(grid.observedCellCount(), observed);
    }
  }
  EXPECT_GT(grid.observedCellCount(), 100);
}

// A frame's returns take no misses from the same frame: a beam grazing a one-cell board the
// other beams hit leaves it occupied. Oracle: per cell, the clamped sum of hits if any return of
// the frame ends there, else of the misses of every beam crossing it.
TEST(OccupancyGrid, FrameReturnsTakeNoMissesFromTheirFrame) {
  const OccupancyGrid::Config c = smallConfig();
  OccupancyGrid grid(c, Eigen::Vector3f::Zero());
  const Eigen::Vector3f origin(0.03F, -0.02F, 0.01F);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  std::vector<Eigen::Vector3f> ends;
  std::vector<std::uint8_t> in_range;
  // A board at z = 0.45 (one cell): half the beams end on it, the others graze past its cells.
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3f on_board(u(rng), 0.5F * u(rng), 0.45F);
    ends.push_back(i % 2 == 0 ? on_board : Eigen::Vector3f(origin + 1.6F * (on_board - origin)));
    in_range.push_back(i % 3 == 0 ? 0 : 1);
  }
  grid.integrate(BeamBatch{origin, ends, in_range});

  std::map<std::tuple<int, int, int>, int> hits, misses;
  for (std::size_t i = 0; i < ends.size(); ++i) {
    if (in_range[i] != 0) {
      const Eigen::Vector3i e = grid.cellOf(ends[i]);
      if (grid.box().contains(e)) ++hits[{e.x(), e.y(), e.z()}];
    }
  }
  for (std::size_t i = 0; i < ends.size(); ++i) {
    struct Collect {
      std::map<std::tuple<int, int, int>, int>* misses;
      bool in_range;
      void operator()(const geometry::CellStep<float>& s) const {
        int& n = (*misses)[{s.x, s.y, s.z}];  // every visited cell gets an entry
        if (!(s.ends_here && in_range)) ++n;
      }
    } collect{&misses, in_range[i] != 0};
    geometry::traverseSegment(origin, ends[i], c.resolution_m, grid.box(), collect);
  }
  int checked_hit_cells = 0;
  for (const auto& [cell, n] : misses) {
    const Eigen::Vector3i g(std::get<0>(cell), std::get<1>(cell), std::get<2>(cell));
    const auto h = hits.find(cell);
    const int expected = h != hits.end() ? std::min(h->second * fixedPoint(c.hit_log_odds), fixedPoint(c.max_log_odds))
                                         : std::max(n * fixedPoint(c.miss_log_odds), fixedPoint(c.min_log_odds));
    EXPECT_EQ(grid.rawLogOdds(g), expected) << g.transpose();
    if (h != hits.end()) ++checked_hit_cells;
  }
  EXPECT_GT(checked_hit_cells, 20);  // grazing beams did cross cells of the board
  for (const auto& [cell, n] : hits) EXPECT_GT(grid.rawLogOdds({std::get<0>(cell), std::get<1>(cell), std::get<2>(cell)}), 0);
}

TEST(OccupancyGrid, BeamSemanticsAndClamping) {
  OccupancyGrid grid(smallConfig(), Eigen::Vector3f::Zero());
  const Eigen::Vector3f o(0.05F, 0.05F, 0.05F);
  const Eigen::Vector3f e(0.55F, 0.05F, 0.05F);
  grid.integrateBeam(o, e, true);
  EXPECT_FLOAT_EQ(grid.logOdds(grid.cellOf(e)), 0.85F);
  EXPECT_FLOAT_EQ(grid.logOdds(grid.cellOf(o)), -0.4F);
  EXPECT_NEAR(grid.probability(grid.cellOf(e)), 1.0 / (1.0 + std::exp(-0.85)), 1e-6);
  for (int k = 0; k < 20; ++k) grid.integrateBeam(o, e, true);
  EXPECT_FLOAT_EQ(grid.logOdds(grid.cellOf(e)), 3.5F);
  EXPECT_FLOAT_EQ(grid.logOdds(grid.cellOf(o)), -2.0F);
  // A no-return beam only frees, also its last cell.
  const Eigen::Vector3f f(0.05F, 0.55F, 0.05F);
  grid.integrateBeam(o, f, false);
  EXPECT_FLOAT_EQ(grid.logOdds(grid.cellOf(f)), -0.4F);
  EXPECT_FLOAT_EQ(grid.entropyBits(Eigen::Vector3i(100, 100, 100)), 1.0F);  // outside: unknown
  // Non-finite or absurd endpoints change nothing and never index out of the buffer.
  const long long before = grid.observedCellCount();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(grid.integrateBeam(o, Eigen::Vector3f(nan, 0.0F, 0.0F), true));
  EXPECT_FALSE(grid.integrateBeam(Eigen::Vector3f(inf, 0.0F, 0.0F), e, true));
  EXPECT_EQ(grid.observedCellCount(), before);
  EXPECT_TRUE(grid.integrateBeam(o, Eigen::Vector3f(3e20F, 1e20F, 0.05F), true));  // cut at the box face
  EXPECT_GT(grid.observedCellCount(), before);
}

TEST(OccupancyGrid, EntropyOfUnknownAndObservedCells) {
  OccupancyGrid grid(smallConfig(), Eigen::Vector3f::Zero());
  const double cells = static_cast<double>(grid.box().volume());
  EXPECT_DOUBLE_EQ(grid.totalEntropyBits(), cells);
  grid.integrateBeam(Eigen::Vector3f(0.05F, 0.05F, 0.05F), Eigen::Vector3f(0.05F, 0.05F, 0.05F), true);
  const double p = 1.0 / (1.0 + std::exp(-0.85));
  const double h = -(p * std::log2(p) + (1 - p) * std::log2(1 - p));
  EXPECT_NEAR(grid.totalEntropyBits(), cells - 1.0 + h, 1e-3);
  const BeamEntropyChange none = grid.beamEntropyChange(Eigen::Vector3f(50, 50, 50), Eigen::Vector3f(51, 50, 50), true);
  EXPECT_EQ(none.total_bits, 0.0F);
}

TEST(OccupancyGrid, MoveClearsOnlyTheSlabThatLeft) {
  OccupancyGrid grid(smallConfig(), Eigen::Vector3f::Zero());
  const geometry::CellBox b = grid.box();
  for (int y = b.min.y(); y < b.max.y(); ++y) {
    const Eigen::Vector3f a = grid.cellCenter(Eigen::Vector3i(b.min.x(), y, 0));
    const Eigen::Vector3f e = grid.cellCenter(Eigen::Vector3i(b.max.x() - 1, y, 0));
    grid.integrateBeam(a, e, true);
  }
  const ExposedSlabs slabs = grid.shiftTo(b.min + Eigen::Vector3i(2, 0, 0));
  ASSERT_EQ(slabs.count, 1);
  EXPECT_EQ(slabs.boxes[0].min.x(), b.max.x());
  EXPECT_EQ(slabs.boxes[0].max.x(), b.max.x() + 2);
  for (int y = b.min.y(); y < b.max.y(); ++y) {
    EXPECT_FLOAT_EQ(grid.logOdds(Eigen::Vector3i(b.min.x() + 2, y, 0)), -0.4F);  // kept
    EXPECT_FLOAT_EQ(grid.logOdds(Eigen::Vector3i(b.max.x() - 1, y, 0)), 0.85F);  // kept
    EXPECT_EQ(grid.rawLogOdds(Eigen::Vector3i(b.max.x(), y, 0)), 0);            // new, unknown
  }
  config::Issues issues;
  OccupancyGrid::Config bad;
  bad.resolution_m = -1.0F;
  bad.miss_log_odds = 0.2F;
  bad.validate(issues);
  EXPECT_EQ(issues.all().size(), 2U);
}

}  // namespace
}  // namespace murmur::mapping
