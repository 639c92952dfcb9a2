#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "robot_agent/mapping/update/mc_ray_tracer.h"
#include "tests/robot_agent/mapping/update/synthetic_frame.h"

namespace murmur::mapping {
namespace {

constexpr std::uint64_t kSeed = 1234;

OccupancyGrid::Config roomGridConfig() {
  OccupancyGrid::Config c;
  c.size_x_cells = 96;
  c.size_y_cells = 80;
  c.size_z_cells = 40;
  return c;
}

std::vector<test::Frame> roomFrames(const test::Room& room) {
  std::vector<test::Frame> frames;
  const float q = 0.5F * std::numbers::pi_v<float>;
  for (int k = 0; k < 4; ++k) frames.push_back(test::renderFrame(room, Eigen::Vector3f(0.0F, 0.0F, 1.5F), q * k));
  frames.push_back(test::renderFrame(room, Eigen::Vector3f(-1.0F, 0.5F, 1.2F), 0.3F));
  return frames;
}

GmmStore storeFrom(const std::vector<test::Frame>& frames) {
  GmmStore store;
  std::uint32_t counter = 0;
  for (const auto& f : frames) {
    for (const auto& c : test::tileComponents(f, 13, 1, counter)) EXPECT_EQ(store.insert(c), GmmStore::Status::kOk);
  }
  return store;
}

int sign(int v) { return (v > 0) - (v < 0); }

// Cells (of `box`) where the two grids differ in stored log-odds.
long long countDifferences(const OccupancyGrid& a, const OccupancyGrid& b, const geometry::CellBox& box) {
  long long n = 0;
  for (int z = box.min.z(); z < box.max.z(); ++z)
    for (int y = box.min.y(); y < box.max.y(); ++y)
      for (int x = box.min.x(); x < box.max.x(); ++x) n += a.rawLogOdds({x, y, z}) != b.rawLogOdds({x, y, z});
  return n;
}

McRayTracer::Config beamByBeam() {
  McRayTracer::Config c;
  c.surface_core_sigma = 0.0F;
  return c;
}

// Metric: over the cells observed (log-odds != 0) in either grid, the fraction whose state
// (occupied l > 0, free l < 0, unknown l = 0) is the same in both.
TEST(McRayTracer, OccupancyFromGmmAgreesWithDirectIntegration) {
  constexpr double kMinAgreement = 0.90;
  const test::Room room;
  const auto frames = roomFrames(room);
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  OccupancyGrid direct(roomGridConfig(), center);
  for (const auto& f : frames) direct.integrate(f.batch());
  const GmmStore store = storeFrom(frames);
  OccupancyGrid rebuilt(roomGridConfig(), center);
  const McRayTracer tracer;
  const auto stats = tracer.traceCells(store, rebuilt.box(), kSeed, rebuilt);
  EXPECT_EQ(stats.components, store.size());
  long long either = 0;
  long long agree = 0;
  const geometry::CellBox b = direct.box();
  for (int z = b.min.z(); z < b.max.z(); ++z)
    for (int y = b.min.y(); y < b.max.y(); ++y)
      for (int x = b.min.x(); x < b.max.x(); ++x) {
        const int d = direct.rawLogOdds({x, y, z});
        const int r = rebuilt.rawLogOdds({x, y, z});
        if (d == 0 && r == 0) continue;
        ++either;
        agree += sign(d) == sign(r);
      }
  const double agreement = static_cast<double>(agree) / static_cast<double>(either);
  RecordProperty("agreement", std::to_string(agreement));
  EXPECT_GE(agreement, kMinAgreement) << agree << " of " << either;
  EXPECT_GT(either, 50000);
}

// Fig. 3: a slab refilled after a move gets only the beam parts inside it, so a move and a
// move back leave exactly the grid a fresh rebuild of the box gives (same samples per
// component); so does the moved box itself.
void expectMoveAndMoveBackEqualsFreshRebuild(const McRayTracer& tracer) {
  constexpr long long kMaxBoundaryCells = 0;  // measure-zero entry cases only; none expected
  const test::Room room;
  const GmmStore store = storeFrom(roomFrames(room));
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  OccupancyGrid grid(roomGridConfig(), center);
  tracer.traceCells(store, grid.box(), kSeed, grid);
  const geometry::CellBox b0 = grid.box();
  const Eigen::Vector3i b1_min = b0.min + Eigen::Vector3i(7, -4, 3);

  const ExposedSlabs out = grid.shiftTo(b1_min);
  ASSERT_EQ(out.count, 3);
  tracer.traceExposed(store, out, kSeed, grid);
  OccupancyGrid fresh1(roomGridConfig(), center);
  fresh1.shiftTo(b1_min);
  tracer.traceCells(store, fresh1.box(), kSeed, fresh1);
  EXPECT_LE(countDifferences(grid, fresh1, grid.box()), kMaxBoundaryCells);

  const ExposedSlabs back = grid.shiftTo(b0.min);
  tracer.traceExposed(store, back, kSeed, grid);
  OccupancyGrid fresh0(roomGridConfig(), center);
  tracer.traceCells(store, fresh0.box(), kSeed, fresh0);
  EXPECT_LE(countDifferences(grid, fresh0, b0), kMaxBoundaryCells);

  // Sensitivity: tracing whole beams into the slab (no trimming) double counts.
  OccupancyGrid untrimmed(roomGridConfig(), center);
  tracer.traceCells(store, untrimmed.box(), kSeed, untrimmed);
  untrimmed.shiftTo(b1_min);
  tracer.traceCells(store, untrimmed.box(), kSeed, untrimmed);
  EXPECT_GT(countDifferences(untrimmed, fresh1, untrimmed.box()), 1000);
}

TEST(McRayTracer, MoveAndMoveBackEqualsFreshRebuild) { expectMoveAndMoveBackEqualsFreshRebuild(McRayTracer()); }

TEST(McRayTracer, MoveAndMoveBackEqualsFreshRebuildBeamByBeam) {
  expectMoveAndMoveBackEqualsFreshRebuild(McRayTracer(beamByBeam()));
}

// A floor seen from 0.25 m above it at a grazing angle: the beam to a floor point 3 m away
// runs 0.5 m inside the floor's cell layer before it ends, through the cells of nearer
// points. Direct integration of the frame (hits first) keeps those cells occupied; so do the
// GMM's beams by default (surface_core_sigma 1). Tracing beam by beam (surface_core_sigma 0,
// the paper's; equal to the oracle loop below) erases most of the floor.
TEST(McRayTracer, ASurfaceSeenAtAGrazingAngleStaysOccupied) {
  constexpr double kMinKept = 0.8;  // measured 0.82 (direct integration: 1 by definition)
  const test::Room room;
  std::vector<test::Frame> frames;
  for (const float yaw : {-0.4F, 0.0F, 0.4F}) frames.push_back(test::renderFrame(room, {-3.5F, 0.0F, 0.25F}, yaw));
  const Eigen::Vector3f center(0.0F, 0.0F, 1.5F);
  OccupancyGrid direct(roomGridConfig(), center);
  for (const auto& f : frames) direct.integrate(f.batch());
  std::vector<GaussianComponent> components;
  std::uint32_t counter = 0;
  for (const auto& f : frames) {
    for (const auto& c : test::tileComponents(f, 13, 1, counter)) components.push_back(c);
  }
  // The paper's sample ends (this is about the batch's hits first, not where a beam stops).
  McRayTracer::Config ends_as_sampled;
  ends_as_sampled.stop_at_surface_core = false;
  const McRayTracer tracer(ends_as_sampled);
  OccupancyGrid hits_first(roomGridConfig(), center);
  tracer.traceComponents(components, kSeed, hits_first);
  OccupancyGrid by_option(roomGridConfig(), center);
  McRayTracer(beamByBeam()).traceComponents(components, kSeed, by_option);
  OccupancyGrid beam_by_beam(roomGridConfig(), center);
  std::vector<Eigen::Vector3f> samples;
  for (const auto& c : components) {
    samples.clear();
    tracer.sample(c, kSeed, samples);
    for (const auto& end : samples) beam_by_beam.integrateBeam(c.origin_W, end, c.in_range);
  }
  // The floor's cells: the layer z in [-0.1, 0) m, where direct integration says occupied.
  long long floor = 0;
  long long kept = 0;
  long long kept_beam_by_beam = 0;
  const geometry::CellBox b = direct.box();
  for (int y = b.min.y(); y < b.max.y(); ++y)
    for (int x = b.min.x(); x < b.max.x(); ++x) {
      const Eigen::Vector3i cell(x, y, -1);
      if (direct.rawLogOdds(cell) <= 0) continue;
      ++floor;
      kept += hits_first.rawLogOdds(cell) > 0;
      kept_beam_by_beam += beam_by_beam.rawLogOdds(cell) > 0;
    }
  ASSERT_GT(floor, 300);
  EXPECT_EQ(countDifferences(by_option, beam_by_beam, b), 0);
  const double fraction = static_cast<double>(kept) / static_cast<double>(floor);
  const double fraction_beam_by_beam = static_cast<double>(kept_beam_by_beam) / static_cast<double>(floor);
  RecordProperty("kept", std::to_string(fraction));
  RecordProperty("kept_beam_by_beam", std::to_string(fraction_beam_by_beam));
  EXPECT_GE(fraction, kMinKept) << kept << " of " << floor << " floor cells";
  EXPECT_LT(fraction_beam_by_beam, fraction - 0.2) << kept_beam_by_beam << " of " << floor;
}

TEST(McRayTracer, TraceComponentsMatchesStoreTraceAndSamplesAreDeterministic) {
  const test::Room room;
  std::uint32_t counter = 0;
  const auto frame = test::renderFrame(room, Eigen::Vector3f(0.5F, 0.0F, 1.0F), 1.0F);
  const auto components = test::tileComponents(frame, 13, 2, counter);
  GmmStore store;
  for (const auto& c : components) store.insert(c);
  const McRayTracer tracer;
  OccupancyGrid a(roomGridConfig(), Eigen::Vector3f(0.0F, 0.0F, 1.5F));
  OccupancyGrid b = a;
  tracer.traceComponents(components, kSeed, a);  // already in id order
  tracer.traceCells(store, b.box(), kSeed, b);
  EXPECT_EQ(countDifferences(a, b, a.box()), 0);
  EXPECT_GT(a.observedCellCount(), 1000);

  GaussianComponent c = components.front();
  c.support = 20000.0F;
  McRayTracer::Config config;
  config.max_samples_per_component = 20000;
  config.in_plane_truncate_sigma = 0.0F;  // the ball alone: its moments below
  const McRayTracer many(config);
  std::vector<Eigen::Vector3f> s1;
  std::vector<Eigen::Vector3f> s2;
  many.sample(c, kSeed, s1);
  many.sample(c, kSeed, s2);
  ASSERT_EQ(s1.size(), 20000U);
  EXPECT_EQ(s1, s2);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : s1) mean += p.cast<double>();
  mean /= static_cast<double>(s1.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : s1) cov += (p.cast<double>() - mean) * (p.cast<double>() - mean).transpose();
  cov /= static_cast<double>(s1.size());
  constexpr double kMomentTolerance = 0.05;  // relative, 20k samples
  // Truncation at 3 sigma scales the covariance by E[chi2_3 | chi2_3 <= 9] / 3
  // = P(chi2_5 <= 9) / P(chi2_3 <= 9).
  constexpr double kTruncatedVarianceFactor = 0.917820;
  EXPECT_LT((mean - c.mean_W.cast<double>()).norm(), kMomentTolerance * std::sqrt(c.covariance.trace()));
  const Eigen::Matrix3d expected = kTruncatedVarianceFactor * c.covariance.cast<double>();
  EXPECT_LT((cov - expected).norm(), kMomentTolerance * expected.norm());
  EXPECT_EQ(tracer.sampleCount(0.0F), 0);
  EXPECT_EQ(tracer.sampleCount(0.2F), 1);
  EXPECT_EQ(tracer.sampleCount(160.0F), 160);
}

}  // namespace
}  // namespace murmur::mapping

namespace murmur::mapping {
namespace {

// A wall patch at x = 2 m seen from the origin: 5 cm thick (1 sigma along x), 0.5 m across.
GaussianComponent wallPatch() {
  GaussianComponent c;
  c.id = ComponentId::make(1, 1, 1);
  c.support = 2000.0F;
  c.origin_W = Eigen::Vector3f(0.0F, 0.0F, 1.0F);
  c.mean_W = Eigen::Vector3f(2.0F, 0.0F, 1.0F);
  c.covariance = Eigen::Vector3f(0.05F * 0.05F, 0.5F * 0.5F, 0.5F * 0.5F).asDiagonal();
  c.in_range = true;
  return c;
}

TEST(McRayTracer, ASurfaceFreesNothingBehindItsCoreAsSeenFromItsOrigin) {
  const std::vector<GaussianComponent> wall{wallPatch()};
  const Eigen::Vector3f center(2.0F, 0.0F, 1.0F);
  McRayTracer::Config stop;
  stop.stop_at_surface_core = true;
  McRayTracer::Config paper;
  paper.stop_at_surface_core = false;
  paper.in_plane_truncate_sigma = 0.0F;  // the paper's sampling: the whole 3-sigma ball
  OccupancyGrid stopped(roomGridConfig(), center), sampled(roomGridConfig(), center);
  McRayTracer(stop).traceComponents(wall, kSeed, stopped);
  McRayTracer(paper).traceComponents(wall, kSeed, sampled);
  // Cells from x = 2.0 m on (index 20) lie behind the core's face at 1.95 m.
  long long freed_behind_stopped = 0, freed_behind_sampled = 0, hit_behind_stopped = 0, hits_off_face = 0, hits = 0;
  const geometry::CellBox b = stopped.box();
  for (int z = b.min.z(); z < b.max.z(); ++z)
    for (int y = b.min.y(); y < b.max.y(); ++y)
      for (int x = b.min.x(); x < b.max.x(); ++x) {
        const Eigen::Vector3i cell(x, y, z);
        if (x >= 20) {
          freed_behind_stopped += stopped.rawLogOdds(cell) < 0;
          freed_behind_sampled += sampled.rawLogOdds(cell) < 0;
          hit_behind_stopped += stopped.rawLogOdds(cell) > 0;
        }
        if (stopped.rawLogOdds(cell) > 0) {
          ++hits;
          hits_off_face += x != 19;  // the face's cells, x in [1.9, 2.0) m
        }
      }
  EXPECT_EQ(freed_behind_stopped, 0);
  EXPECT_EQ(hit_behind_stopped, 0);
  // The Gaussian's far tail: beams through the surface free the cells in front of their ends.
  EXPECT_GT(freed_behind_sampled, 10);
  EXPECT_GT(hits, 100);
  // Samples in front of the face keep their place (tail hits in free space): few of them.
  EXPECT_LT(static_cast<double>(hits_off_face), 0.2 * static_cast<double>(hits));
}

}  // namespace
}  // namespace murmur::mapping

namespace murmur::mapping {
namespace {

// In-plane truncation keeps a planar patch's samples within sqrt(3) sigma along both in-plane
// axes (a uniform patch's extent), its normal axis within the 3-sigma ball; the ball alone lets
// samples past the patch's edges. A rotated patch checks that the box is taken in the
// component's own axes.
TEST(McRayTracer, InPlaneTruncationKeepsSamplesOnThePatch) {
  GaussianComponent c;
  c.id = ComponentId::make(1, 1, 7);
  c.support = 4000.0F;
  c.origin_W = Eigen::Vector3f(0.0F, 0.0F, 1.0F);
  c.mean_W = Eigen::Vector3f(2.0F, 0.5F, 1.2F);
  const Eigen::Matrix3f R = Eigen::AngleAxisf(0.7F, Eigen::Vector3f(0.3F, 1.0F, 0.2F).normalized()).toRotationMatrix();
  const Eigen::Vector3f sigma(0.03F, 0.8F, 1.5F);  // normal, then the plane's two axes
  c.covariance = R * sigma.cwiseAbs2().asDiagonal() * R.transpose();
  c.in_range = true;
  McRayTracer::Config box_config;
  box_config.in_plane_truncate_sigma = std::sqrt(3.0F);
  const McRayTracer boxed(box_config);
  McRayTracer::Config ball_config;
  ball_config.in_plane_truncate_sigma = 0.0F;
  const McRayTracer ball(ball_config);
  std::vector<Eigen::Vector3f> in_box;
  std::vector<Eigen::Vector3f> in_ball;
  boxed.sample(c, kSeed, in_box);
  ball.sample(c, kSeed, in_ball);
  ASSERT_EQ(in_box.size(), 4000U);
  ASSERT_EQ(in_ball.size(), 4000U);
  const auto along = [&](const Eigen::Vector3f& p, int axis) { return R.col(axis).dot(p - c.mean_W) / sigma(axis); };
  float widest_box = 0.0F;
  int ball_outside = 0;
  for (const Eigen::Vector3f& p : in_box) {
    const Eigen::Vector3f z(along(p, 0), along(p, 1), along(p, 2));
    EXPECT_LE(z.norm(), 3.0F + 1e-3F);
    widest_box = std::max({widest_box, std::abs(z(1)), std::abs(z(2))});
  }
  for (const Eigen::Vector3f& p : in_ball)
    if (std::abs(along(p, 1)) > std::sqrt(3.0F) + 1e-3F || std::abs(along(p, 2)) > std::sqrt(3.0F) + 1e-3F) ++ball_outside;
  EXPECT_LE(widest_box, std::sqrt(3.0F) + 1e-3F);
  EXPECT_GT(widest_box, 1.6F);  // the box is filled to its edges
  // P(|z| > sqrt 3) = 0.083 per axis: about 16 % of the ball's samples lie off the patch.
  EXPECT_GT(ball_outside, 400);
  // Free-space (no-return) components keep the ball.
  c.in_range = false;
  std::vector<Eigen::Vector3f> no_return;
  boxed.sample(c, kSeed, no_return);
  EXPECT_EQ(no_return, in_ball);
  config::Issues issues;
  McRayTracer::Config bad;
  bad.in_plane_truncate_sigma = 0.5F;
  bad.validate(issues);
  EXPECT_EQ(issues.all().size(), 1U);
}

}  // namespace
}  // namespace murmur::mapping
