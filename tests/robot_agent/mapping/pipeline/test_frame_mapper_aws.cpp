#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "robot_agent/mapping/em/gmm_fitter.h"
#include "robot_agent/mapping/em/mixture_likelihood.h"
#include "robot_agent/mapping/frame/depth_to_points.h"
#include "robot_agent/mapping/pipeline/component_quantizer.h"
#include "robot_agent/mapping/pipeline/solo_map.h"
#include "tests/robot_agent/mapping/pipeline/rendered_frames.h"
#include "world_sim/motion/collision_checker.h"

namespace murmur::mapping {
namespace {

constexpr std::uint64_t kSeed = 5;
constexpr double kPi = std::numbers::pi;

// The walking tests use a 5 m sensor (the grid docs' range); the EM test the default 10 m camera.
const test::FrameSource& awsSource() {
  static const test::FrameSource source(test::awsWarehouseMesh(), 160, 120, 5.0);
  return source;
}
const test::FrameSource& awsLongRangeSource() {
  static const test::FrameSource source(test::awsWarehouseMesh(), 160, 120, 10.0);
  return source;
}

// Textbook dense EM (Bishop, PRML 9.2.2) in double: every point against every component, the
// N x J responsibilities stored, two-pass covariances, plus the fitter's eigenvalue floor so
// that both optimise the same model. Slow on purpose: the oracle.
std::vector<GaussianComponent> textbookEm(std::span<const Eigen::Vector3f> points,
                                          std::span<const GaussianComponent> initial, int iterations, double floor_m2) {
  const std::size_t n = points.size();
  const std::size_t J = initial.size();
  std::vector<Eigen::Vector3d> mean(J);
  std::vector<Eigen::Matrix3d> cov(J);
  std::vector<double> weight(J);
  double total = 0.0;
  for (const GaussianComponent& c : initial) total += c.support;
  for (std::size_t j = 0; j < J; ++j) {
    mean[j] = initial[j].mean_W.cast<double>();
    cov[j] = initial[j].covariance.cast<double>();
    weight[j] = initial[j].support / total;
  }
  std::vector<double> resp(n * J);
  std::vector<Eigen::Matrix3d> precision(J);
  std::vector<double> log_norm(J);
  for (int it = 0; it < iterations; ++it) {
    for (std::size_t j = 0; j < J; ++j) {
      precision[j] = cov[j].inverse();
      log_norm[j] = weight[j] > 0.0 ? std::log(weight[j]) - 0.5 * std::log(cov[j].determinant()) -
                                          1.5 * std::log(2.0 * kPi)
                                    : -std::numeric_limits<double>::infinity();
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d x = points[i].cast<double>();
      double best = -std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < J; ++j) {
        const Eigen::Vector3d d = x - mean[j];
        resp[i * J + j] = log_norm[j] - 0.5 * d.dot(precision[j] * d);
        best = std::max(best, resp[i * J + j]);
      }
      double s = 0.0;
      for (std::size_t j = 0; j < J; ++j) s += std::exp(resp[i * J + j] - best);
      for (std::size_t j = 0; j < J; ++j) resp[i * J + j] = std::exp(resp[i * J + j] - best) / s;
    }
    for (std::size_t j = 0; j < J; ++j) {
      double nk = 0.0;
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < n; ++i) {
        nk += resp[i * J + j];
        m += resp[i * J + j] * points[i].cast<double>();
      }
      if (nk <= 0.0) {
        weight[j] = 0.0;
        continue;
      }
      m /= nk;
      Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d d = points[i].cast<double>() - m;
        s += resp[i * J + j] * d * d.transpose();
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s / nk);
      mean[j] = m;
      cov[j] = es.eigenvectors() * es.eigenvalues().cwiseMax(floor_m2).asDiagonal() * es.eigenvectors().transpose();
      weight[j] = nk / static_cast<double>(n);
    }
  }
  std::vector<GaussianComponent> out;
  for (std::size_t j = 0; j < J; ++j) {
    if (weight[j] <= 0.0) continue;
    GaussianComponent c = initial[j];
    c.mean_W = mean[j].cast<float>();
    c.covariance = cov[j].cast<float>();
    c.support = static_cast<float>(weight[j] * static_cast<double>(n));
    out.push_back(c);
  }
  return out;
}

// Issue 4's EM test on a rendered frame of the AWS warehouse. The fitter exposes its
// initialisation (initialMixture), so the dense EM starts from exactly the same mixture and runs
// the same number of iterations the fast EM ran; both results are scored with the same exact
// (untruncated) mean log-likelihood. The wire snapping must cost next to nothing on top.
TEST(FrameMapperAws, FastEmMatchesTextbookEmOnARenderedFrame) {
  constexpr double kLogLikelihoodTolNats = 0.05;
  constexpr double kSnapLossTolNats = 0.01;
  if (!test::haveAwsWarehouse()) GTEST_SKIP() << "AWS warehouse not found: " << test::awsWarehousePath();
  const test::RenderedFrame f = awsLongRangeSource().at(test::awsAislePoint(-7.0), 0.5 * kPi);
  PointCloud cloud;
  ASSERT_EQ(DepthToPoints().convert(f.view(), cloud), DepthToPoints::Status::kOk);
  std::vector<Eigen::Vector3f> points;
  std::vector<PixelIndex> pixels;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.in_range[i] == 0) continue;
    points.push_back(cloud.points_W[i]);
    pixels.push_back(cloud.pixels[i]);
  }
  ASSERT_GT(points.size(), 10000U);
  GmmFitter fitter;
  std::vector<GaussianComponent> fast;
  const GmmFitter::Stats s = fitter.fitPoints(points, pixels, cloud.origin_W, true, fast);
  const std::vector<GaussianComponent> initial = fitter.initialMixture(points, pixels);
  ASSERT_EQ(static_cast<int>(initial.size()), s.initial_components);
  const std::vector<GaussianComponent> dense =
      textbookEm(points, initial, s.iterations, fitter.config().covariance_floor_m2);
  const double ll_fast = meanLogLikelihood(points, fast);
  const double ll_dense = meanLogLikelihood(points, dense);
  RecordProperty("ll_fast", std::to_string(ll_fast));
  RecordProperty("ll_dense", std::to_string(ll_dense));
  EXPECT_NEAR(ll_fast, ll_dense, kLogLikelihoodTolNats) << s.iterations << " iterations";
  EXPECT_GT(ll_fast, meanLogLikelihood(points, initial));
  std::vector<GaussianComponent> snapped;
  for (const GaussianComponent& c : fast) {
    const auto q = component_quantizer::snap(c);
    if (q) snapped.push_back(*q);
  }
  EXPECT_EQ(snapped.size(), fast.size());
  EXPECT_NEAR(meanLogLikelihood(points, snapped), ll_fast, kSnapLossTolNats);
}

// The first frame in the warehouse: in-range component means on the shelves, boxes and walls
// (distance to the nearest triangle). Clutter puts more components across edges than in the
// room, and a few span a gap (two shelf levels, a box and the shelf behind it): measured 91 %
// within 5 cm, the worst 0.68 m off any surface.
TEST(FrameMapperAws, FirstFrameComponentsLieOnTheSurfaces) {
  constexpr double kOnSurfaceM = 0.05;
  constexpr double kMinFractionOnSurface = 0.85;
  constexpr double kMaxOffSurfaceM = 1.0;
  if (!test::haveAwsWarehouse()) GTEST_SKIP() << "AWS warehouse not found: " << test::awsWarehousePath();
  SoloMap mapper(FrameMapper::Config{}, 3, 1);
  const test::RenderedFrame f = awsLongRangeSource().at(test::awsAislePoint(-7.0), 0.5 * kPi);
  const FrameResult r = mapper.process(f.view(), f.body_W, kSeed);
  ASSERT_EQ(r.status, FrameResult::Status::kOk);
  const motion::CollisionChecker surfaces(test::awsWarehouseMesh(), motion::CollisionChecker::Config{});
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
  ASSERT_GE(in_range, 40U);
  const double fraction = static_cast<double>(on_surface) / static_cast<double>(in_range);
  RecordProperty("fraction_on_surface", std::to_string(fraction));
  RecordProperty("worst_m", std::to_string(worst));
  EXPECT_GE(fraction, kMinFractionOnSurface) << on_surface << " of " << in_range;
  EXPECT_LE(worst, kMaxOffSurfaceM);
}

// Down an aisle and back at 1 m/s (0.25 m per frame here): cells that left the box behind
// the robot come back by MC ray tracing from the GMM. At the end the robot's grid agrees with
// a grid built directly from every frame's points (same box) on the cells either observed.
TEST(FrameMapperAws, GridRebuiltAlongAPathAgreesWithDirectIntegration) {
  constexpr double kMinAgreement = 0.85;
  constexpr double kStepM = 0.25;
  constexpr double kTravelM = 7.0;
  if (!test::haveAwsWarehouse()) GTEST_SKIP() << "AWS warehouse not found: " << test::awsWarehousePath();
  FrameMapper::Config config;  // a small box (8 x 8 x 4 m) so that the walk leaves it
  config.grid.size_x_cells = 80;
  config.grid.size_y_cells = 80;
  config.grid.size_z_cells = 40;
  SoloMap mapper(config, 1, 1);
  std::vector<PointCloud> clouds;
  long long refilled = 0;
  std::size_t mc_samples = 0;
  std::size_t novel_back = 0;
  std::size_t points_back = 0;
  const int steps = static_cast<int>(kTravelM / kStepM);
  const double y0 = -7.5;
  for (int leg = 0; leg < 2; ++leg) {
    for (int k = 0; k <= steps; ++k) {
      const double y = leg == 0 ? y0 + kStepM * k : y0 + kTravelM - kStepM * k;
      const double yaw = leg == 0 ? 0.5 * kPi : -0.5 * kPi;
      const test::RenderedFrame f = awsSource().at(test::awsAislePoint(y), yaw);
      const FrameResult r = mapper.process(f.view(), f.body_W, kSeed);
      ASSERT_EQ(r.status, FrameResult::Status::kOk);
      clouds.push_back(mapper.mapper().lastCloud());
      refilled += r.stats.slab_cells_refilled;
      mc_samples += r.stats.mc_samples;
      if (leg == 1 && k > steps / 2) {  // back where the map came from the GMM
        novel_back += r.stats.novel;
        points_back += r.stats.points_in;
      }
    }
  }
  EXPECT_GT(refilled, 0);
  EXPECT_GT(mc_samples, 10000U);
  // Looking the other way, so not novel by itself: refilled cells make most of it known.
  RecordProperty("novel_fraction_on_return", std::to_string(static_cast<double>(novel_back) / points_back));
  OccupancyGrid direct(config.grid, test::awsAislePoint(y0).cast<float>());
  ASSERT_EQ(direct.box().min, mapper.grid().box().min);
  for (const PointCloud& c : clouds) test::integrateCloud(c, direct);
  long long observed = 0;
  const double agreement = test::gridAgreement(mapper.grid(), direct, direct.box(), observed);
  RecordProperty("agreement", std::to_string(agreement));
  EXPECT_GE(agreement, kMinAgreement) << observed << " cells observed";
  EXPECT_GT(observed, 20000);
}

}  // namespace
}  // namespace murmur::mapping
