#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "robot_agent/mapping/pipeline/solo_map.h"
#include "tests/robot_agent/mapping/pipeline/rendered_frames.h"
#include "world_sim/motion/collision_checker.h"

namespace murmur::mapping {
namespace {

constexpr std::uint64_t kSeed = 99;
constexpr std::uint16_t kRobot = 4;
constexpr std::uint16_t kIncarnation = 2;
constexpr double kPi = std::numbers::pi;

// Room-sized grid (the room is 8 x 6 x 3.1 m) so that the tests stay fast.
FrameMapper::Config roomConfig() {
  FrameMapper::Config c;
  c.grid.size_x_cells = 96;
  c.grid.size_y_cells = 80;
  c.grid.size_z_cells = 40;
  return c;
}

class FrameMapperRoom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mesh_ = std::make_unique<scene::TriangleMesh>(test::boxRoom());
    source_ = std::make_unique<test::FrameSource>(*mesh_, 160, 120, 6.0);
  }
  static void TearDownTestSuite() {
    source_.reset();
    mesh_.reset();
  }
  static test::RenderedFrame frame(const Eigen::Vector3d& body_W, double yaw_rad) {
    return source_->at(body_W, yaw_rad);
  }
  static FrameResult process(SoloMap& m, const test::RenderedFrame& f) {
    return m.process(f.view(), f.body_W, kSeed);
  }
  static std::unique_ptr<scene::TriangleMesh> mesh_;
  static std::unique_ptr<test::FrameSource> source_;
};
std::unique_ptr<scene::TriangleMesh> FrameMapperRoom::mesh_;
std::unique_ptr<test::FrameSource> FrameMapperRoom::source_;

TEST_F(FrameMapperRoom, FirstFrameComponentsLieOnTheSurfaces) {
  // A component fitted to one plane has its mean on it; one spanning an edge of the room (wall
  // and floor) sits inside the corner, a few centimetres off both planes.
  constexpr double kOnSurfaceM = 0.03;
  constexpr double kMinFractionOnSurface = 0.8;
  constexpr double kMaxOffSurfaceM = 0.3;
  SoloMap mapper(roomConfig(), kRobot, kIncarnation);
  const test::RenderedFrame f = frame({-1.0, 0.2, 1.4}, 0.3);
  const FrameResult r = process(mapper, f);
  ASSERT_EQ(r.status, FrameResult::Status::kOk);
  EXPECT_EQ(r.stats.points_in, 160U * 120U);
  EXPECT_GE(r.stats.novel, r.stats.points_in * 95 / 100);  // empty grid: (almost) all novel
  EXPECT_EQ(r.stats.matched, 0U);                          // empty store
  ASSERT_GE(r.added.size(), 100U);                         // about 19,200 / R_c = 120
  const motion::CollisionChecker surfaces(*mesh_, motion::CollisionChecker::Config{});
  std::size_t in_range = 0;
  std::size_t on_surface = 0;
  double worst = 0.0;
  for (const GaussianComponent& c : r.added) {
    if (!c.in_range) continue;
    ++in_range;
    const double d = surfaces.clearance(c.mean_W.cast<double>(), 1.0);
    on_surface += d <= kOnSurfaceM;
    worst = std::max(worst, d);
  }
  ASSERT_GT(in_range, 0U);
  EXPECT_GE(static_cast<double>(on_surface) / static_cast<double>(in_range), kMinFractionOnSurface)
      << on_surface << " of " << in_range;
  EXPECT_LE(worst, kMaxOffSurfaceM);
  EXPECT_EQ(mapper.store().size(), r.added.size());
}

TEST_F(FrameMapperRoom, SameFrameAgainRaisesSupportsInsteadOfAddingComponents) {
  constexpr double kMaxRepeatNewFraction = 0.05;
  constexpr double kMaxRepeatNovelFraction = 0.2;
  SoloMap mapper(roomConfig(), kRobot, kIncarnation);
  const test::RenderedFrame f = frame({-1.0, 0.2, 1.4}, 0.3);
  const FrameResult first = process(mapper, f);
  const FrameResult second = process(mapper, f);
  RecordProperty("repeat_new_components", static_cast<int>(second.added.size()));
  EXPECT_LE(static_cast<double>(second.added.size()), kMaxRepeatNewFraction * static_cast<double>(first.added.size()))
      << second.added.size() << " new of " << first.added.size();
  // Novelty is the filter's business (docs/mapping.md); here the repeat leaves ~13 % novel,
  // mostly grazing floor and ceiling beams, and those are absorbed by component updates.
  EXPECT_LE(static_cast<double>(second.stats.novel), kMaxRepeatNovelFraction * static_cast<double>(second.stats.points_in));
  EXPECT_GE(second.stats.matched, second.stats.em_points);  // most remaining novel points are absorbed
  ASSERT_FALSE(second.support_increments.empty());
  for (const SupportIncrement& s : second.support_increments) {
    const auto it = std::find_if(first.added.begin(), first.added.end(),
                                 [&](const GaussianComponent& c) { return c.id == s.id; });
    ASSERT_NE(it, first.added.end());
    EXPECT_GT(s.delta, 0.0F);
    EXPECT_EQ(mapper.store().find(s.id)->component.support, it->support + s.delta);  // applied once, as emitted
  }
  EXPECT_TRUE(std::is_sorted(second.support_increments.begin(), second.support_increments.end(),
                             [](const SupportIncrement& a, const SupportIncrement& b) { return a.id < b.id; }));
}

TEST_F(FrameMapperRoom, NewAreaCreatesNewComponentsWithUniqueIds) {
  constexpr double kMinNewAreaFraction = 0.5;
  SoloMap mapper(roomConfig(), kRobot, kIncarnation);
  const FrameResult first = process(mapper, frame({-1.0, 0.2, 1.4}, 0.3));
  const FrameResult behind = process(mapper, frame({-1.0, 0.2, 1.4}, 0.3 + kPi));
  EXPECT_GE(static_cast<double>(behind.added.size()), kMinNewAreaFraction * static_cast<double>(first.added.size()));
  EXPECT_GE(behind.stats.novel, behind.stats.points_in * 8 / 10);
  std::set<std::uint64_t> ids;
  std::uint32_t expected_counter = 1;
  for (const FrameResult* r : {&first, &behind}) {
    ASSERT_FALSE(r->added.empty());
    const Eigen::Vector3f origin_W = r->added.front().origin_W;
    for (const GaussianComponent& c : r->added) {
      EXPECT_TRUE(ids.insert(c.id.value).second);
      EXPECT_EQ(c.id.robot(), kRobot);
      EXPECT_EQ(c.id.incarnation(), kIncarnation);
      EXPECT_EQ(c.id.counter(), expected_counter++);  // no gaps: nothing was dropped here
      EXPECT_EQ(c.origin_W, origin_W);  // one sensor origin per frame
    }
  }
  EXPECT_EQ(mapper.store().size(), ids.size());
  EXPECT_EQ(mapper.mapper().nextCounter(), expected_counter);
  EXPECT_EQ(behind.added.front().origin_W, mapper.mapper().lastCloud().origin_W);
}

TEST_F(FrameMapperRoom, StatsAndInjectedTimeSource) {
  double clock_s = 0.0;
  SoloMap mapper(roomConfig(), kRobot, kIncarnation, [&clock_s] { return clock_s += 1.0; });
  const FrameResult r = process(mapper, frame({0.0, -1.0, 1.5}, 1.0));
  const FrameStats& s = r.stats;
  EXPECT_EQ(s.raw_depth_bytes, 160U * 120U * 2U);
  EXPECT_EQ(s.novel_points_bytes, 12U * s.novel + 12U);
  EXPECT_EQ(s.matched + s.em_points, s.novel);
  EXPECT_EQ(s.new_components + s.dropped_unrepresentable, static_cast<std::size_t>(r.added.size() + s.dropped_unrepresentable));
  EXPECT_EQ(s.delta_bytes, 28U * s.new_components + 8U * s.support_updates);
  EXPECT_EQ(s.store_components, mapper.store().size());
  EXPECT_EQ(s.map_file_bytes, 24U + 61U * s.store_components);
  EXPECT_EQ(s.map_wire_bytes, 28U * s.store_components);
  // The fake clock ticks 1 s per reading: every step took exactly one tick.
  for (const double step : {s.timings.points_s, s.timings.slide_s, s.timings.novelty_s, s.timings.integrate_s,
                            s.timings.update_s, s.timings.em_s, s.timings.insert_s}) {
    EXPECT_EQ(step, 1.0);
  }
  EXPECT_EQ(s.timings.total_s, 7.0);
  // Without a time source, no clock is read at all: durations are 0.
  SoloMap no_clock(roomConfig(), kRobot, kIncarnation);
  EXPECT_EQ(process(no_clock, frame({0.0, -1.0, 1.5}, 1.0)).stats.timings.total_s, 0.0);
}

TEST_F(FrameMapperRoom, BadFrameChangesNothing) {
  SoloMap mapper(roomConfig(), kRobot, kIncarnation);
  test::RenderedFrame f = frame({0.0, 0.0, 1.5}, 0.0);
  sensor::DepthImage v = f.view();
  v.depth_mm = v.depth_mm.first(10);  // inconsistent size
  const FrameResult r = mapper.process(v, f.body_W, kSeed);
  EXPECT_EQ(r.status, FrameResult::Status::kBadFrame);
  EXPECT_TRUE(r.added.empty());
  EXPECT_EQ(mapper.store().size(), 0U);
  EXPECT_EQ(mapper.grid().observedCellCount(), 0);
}

// A teammate's map, received as components, lets a robot that saw nothing itself see the room:
// its grid agrees with the grid built directly from the teammate's points.
TEST_F(FrameMapperRoom, IntegrateRemoteShowsATeammatesMap) {
  constexpr double kMinAgreement = 0.85;
  const Eigen::Vector3d centre(0.0, 0.0, 1.5);
  SoloMap a(roomConfig(), 1, 1);
  OccupancyGrid direct(roomConfig().grid, centre.cast<float>());
  std::vector<GaussianComponent> shared;
  for (int k = 0; k < 4; ++k) {
    const test::RenderedFrame f = frame(centre, 0.5 * kPi * k + 0.2);
    const FrameResult r = a.process(f.view(), centre, kSeed);
    test::integrateCloud(a.mapper().lastCloud(), direct);
    shared.insert(shared.end(), r.added.begin(), r.added.end());
  }
  SoloMap b(roomConfig(), 2, 1);
  b.slideTo(centre, kSeed);
  const InsertResult rr = b.insert(shared, kSeed);
  EXPECT_EQ(rr.inserted, shared.size());
  EXPECT_EQ(rr.trace.traced, shared.size());
  EXPECT_EQ(b.store().size(), a.store().size());
  long long observed = 0;
  const double agreement = test::gridAgreement(b.grid(), direct, direct.box(), observed);
  RecordProperty("agreement", std::to_string(agreement));
  EXPECT_GE(agreement, kMinAgreement) << observed << " cells observed";
  EXPECT_GT(observed, 50000);
  // Re-delivery is idempotent: duplicates are neither inserted nor traced again.
  const long long before = b.grid().observedCellCount();
  const double entropy_before = b.grid().totalEntropyBits();
  const InsertResult again = b.insert(shared, kSeed);
  EXPECT_EQ(again.duplicates, shared.size());
  EXPECT_EQ(again.trace.traced, 0U);
  EXPECT_EQ(b.grid().observedCellCount(), before);
  EXPECT_EQ(b.grid().totalEntropyBits(), entropy_before);
}

struct KeyCounter {
  int n = 0;
  template <class T>
  void operator()(const char*, T&) { ++n; }
};

TEST(FrameMapperConfig, ValidatesSubConfigsAndCrossChecks) {
  FrameMapper::Config c;
  config::Issues ok;
  c.validate(ok);
  EXPECT_TRUE(ok.empty());
  c.grid.resolution_m = -1.0F;
  c.updater.d_ll = 16.0F;  // beyond the store's 3-sigma index
  c.em.points_per_component = 0;
  config::Issues bad;
  c.validate(bad);
  std::set<std::string> keys;
  for (const auto& issue : bad.all()) keys.insert(issue.key);
  EXPECT_TRUE(keys.count("grid.resolution_m"));
  EXPECT_TRUE(keys.count("updater.d_ll"));
  EXPECT_TRUE(keys.count("em.points_per_component"));
  KeyCounter counter;
  c.visitFields(counter);
  EXPECT_EQ(counter.n, 8);
}

}  // namespace
}  // namespace murmur::mapping
