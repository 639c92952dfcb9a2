#include "robot_agent/mapping/em/gmm_fitter.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "robot_agent/mapping/em/mixture_likelihood.h"
#include "robot_agent/mapping/frame/depth_to_points.h"
#include "tests/robot_agent/mapping/em/dense_em_oracle.h"
#include "tests/robot_agent/mapping/frame/synthetic_depth_scene.h"

namespace murmur::mapping {
namespace {

constexpr double kMeanTolM = 0.03;           // recovered mean vs true mean
constexpr double kCovRelTol = 0.10;          // ||Sigma_fit - Sigma_true||_F / ||Sigma_true||_F
constexpr double kSupportRelTol = 0.03;      // recovered support vs true sample count
constexpr double kLogLikelihoodTolNats = 0.05;  // fast vs dense EM, per point (issue 4)

struct TrueComponent {
  Eigen::Vector3d mean;
  Eigen::Matrix3d covariance;
  int samples;
};

Eigen::Matrix3d rotatedCovariance(double yaw, double pitch, const Eigen::Vector3d& sigmas_m) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY())).toRotationMatrix();
  return R * sigmas_m.cwiseAbs2().asDiagonal() * R.transpose();
}

TEST(GmmFitter, RecoversTheMeansAndCovariancesOfAKnownMixture) {
  // Four anisotropic components along a line (median bisection then separates them cleanly).
  const std::vector<TrueComponent> truth = {
      {Eigen::Vector3d(0, 0, 1), rotatedCovariance(0.3, 0.2, {0.30, 0.10, 0.02}), 3000},
      {Eigen::Vector3d(3, 0.5, 1.5), rotatedCovariance(1.1, -0.4, {0.20, 0.15, 0.05}), 3000},
      {Eigen::Vector3d(6, -0.5, 0.5), rotatedCovariance(-0.7, 0.9, {0.40, 0.05, 0.03}), 3000},
      {Eigen::Vector3d(9, 0, 2), rotatedCovariance(2.0, 0.1, {0.10, 0.10, 0.10}), 3000},
  };
  std::mt19937 rng(42);
  std::normal_distribution<double> normal;
  std::vector<Eigen::Vector3f> points;
  for (const TrueComponent& t : truth) {
    const Eigen::Matrix3d L = t.covariance.llt().matrixL();
    for (int i = 0; i < t.samples; ++i) {
      const Eigen::Vector3d z(normal(rng), normal(rng), normal(rng));
      points.push_back((t.mean + L * z).cast<float>());
    }
  }
  std::shuffle(points.begin(), points.end(), rng);
  GmmFitter::Config config;
  config.points_per_component = 3000;  // J = 4
  config.max_iterations = 100;
  config.log_likelihood_tolerance = 1e-6;
  GmmFitter fitter(config);
  std::vector<GaussianComponent> fitted;
  const GmmFitter::Stats stats = fitter.fitPoints(points, {}, Eigen::Vector3f(1, 2, 3), true, fitted);
  ASSERT_EQ(fitted.size(), truth.size());
  EXPECT_EQ(stats.initial_components, 4);
  EXPECT_TRUE(stats.converged);
  for (const TrueComponent& t : truth) {
    const GaussianComponent* best = nullptr;
    for (const GaussianComponent& c : fitted) {
      if (!best || (c.mean_W.cast<double>() - t.mean).norm() < (best->mean_W.cast<double>() - t.mean).norm()) best = &c;
    }
    EXPECT_LT((best->mean_W.cast<double>() - t.mean).norm(), kMeanTolM);
    EXPECT_LT((best->covariance.cast<double>() - t.covariance).norm() / t.covariance.norm(), kCovRelTol);
    EXPECT_NEAR(best->support, t.samples, kSupportRelTol * t.samples);
    EXPECT_EQ(best->id.value, 0U);
    EXPECT_TRUE(best->origin_W.isApprox(Eigen::Vector3f(1, 2, 3)));
    EXPECT_TRUE(best->in_range);
  }
}

struct SplitCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<PixelIndex> pixels;
};

SplitCloud selectRange(const PointCloud& cloud, bool in_range) {
  SplitCloud s;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if ((cloud.in_range[i] != 0) != in_range) continue;
    s.points.push_back(cloud.points_W[i]);
    s.pixels.push_back(cloud.pixels[i]);
  }
  return s;
}

std::vector<GaussianComponent> onlyRange(const std::vector<GaussianComponent>& all, bool in_range) {
  std::vector<GaussianComponent> out;
  for (const GaussianComponent& c : all)
    if (c.in_range == in_range) out.push_back(c);
  return out;
}

// The frame comes from testing::warehouseTestFrame: replace it by a world_sim rendering of the
// AWS warehouse when that exists; the assertions do not depend on the scene.
void expectFastMatchesDense(int width, int height, float max_range_m) {
  const testing::TestFrame frame = testing::warehouseTestFrame(width, height, max_range_m);
  PointCloud cloud;
  ASSERT_EQ(DepthToPoints().convert(frame.view(), cloud), DepthToPoints::Status::kOk);
  GmmFitter fitter;
  std::vector<GaussianComponent> fast;
  const GmmFitter::FrameStats stats = fitter.fit(cloud, fast);
  for (const bool in_range : {true, false}) {
    SCOPED_TRACE(in_range ? "returns" : "no-return beams");
    const GmmFitter::Stats& s = in_range ? stats.in_range : stats.out_of_range;
    const SplitCloud set = selectRange(cloud, in_range);
    if (set.points.empty()) continue;
    EXPECT_EQ(s.points, set.points.size());
    // J = |Z| / R_c groups, and more where the thickness bound cuts one (returns only).
    const std::vector<GaussianComponent> initial = fitter.initialMixture(set.points, set.pixels, in_range);
    const int j = static_cast<int>(std::max<std::size_t>(1, set.points.size() / 160));
    EXPECT_EQ(s.initial_components, static_cast<int>(initial.size()));
    if (in_range) {
      EXPECT_GE(s.initial_components, j);
    } else {
      EXPECT_EQ(s.initial_components, j);
    }
    const testing::DenseEmResult dense =
        testing::denseEm(set.points, initial, s.iterations, fitter.config().covariance_floor_m2);
    const double ll_fast = meanLogLikelihood(set.points, onlyRange(fast, in_range));
    const double ll_dense = meanLogLikelihood(set.points, dense.components);
    const double ll_initial = meanLogLikelihood(set.points, initial);
    EXPECT_NEAR(ll_fast, ll_dense, kLogLikelihoodTolNats);
    EXPECT_GT(ll_fast, ll_initial);  // EM improved on its start
    EXPECT_NEAR(s.mean_log_likelihood, dense.mean_log_likelihood.back(), kLogLikelihoodTolNats);
    double support = 0;
    for (const GaussianComponent& c : onlyRange(fast, in_range)) {
      support += c.support;
      EXPECT_TRUE(c.mean_W.allFinite() && c.covariance.allFinite());
      EXPECT_TRUE(c.origin_W.isApprox(cloud.origin_W));
    }
    EXPECT_NEAR(support, static_cast<double>(set.points.size()), 1e-3 * static_cast<double>(set.points.size()));
  }
}

TEST(GmmFitter, MatchesDenseTextbookEmOnADepthFrame) { expectFastMatchesDense(160, 120, 25.0F); }

TEST(GmmFitter, MatchesDenseTextbookEmOnReturnsAndNoReturnBeams) { expectFastMatchesDense(80, 60, 9.0F); }

TEST(GmmFitter, PixelTileInitialisationAlsoMatchesDenseEm) {
  const testing::TestFrame frame = testing::warehouseTestFrame(80, 60);
  PointCloud cloud;
  ASSERT_EQ(DepthToPoints().convert(frame.view(), cloud), DepthToPoints::Status::kOk);
  GmmFitter::Config config;
  config.initialisation = EmInitialisation::kPixelTiles;
  GmmFitter fitter(config);
  std::vector<GaussianComponent> fast;
  const GmmFitter::Stats s = fitter.fitPoints(cloud.points_W, cloud.pixels, cloud.origin_W, true, fast);
  const std::vector<GaussianComponent> initial = fitter.initialMixture(cloud.points_W, cloud.pixels);
  const testing::DenseEmResult dense = testing::denseEm(cloud.points_W, initial, s.iterations, config.covariance_floor_m2);
  EXPECT_NEAR(meanLogLikelihood(cloud.points_W, fast), meanLogLikelihood(cloud.points_W, dense.components),
              kLogLikelihoodTolNats);
}

TEST(GmmFitter, ReusedFitterGivesTheSameResult) {
  // Buffers are reused between calls: a fit must not depend on what the fitter did before.
  const testing::TestFrame a = testing::warehouseTestFrame(64, 48, 9.0F);
  const testing::TestFrame b = testing::renderSyntheticFrame(
      testing::SyntheticScene{}, 80, 60, 70.0, 25.0F,
      testing::cameraLookingAlong(Eigen::Vector3d(15.0, 3.0, 2.5), 2.6), 0.005, 3);
  PointCloud cloud_a;
  PointCloud cloud_b;
  DepthToPoints().convert(a.view(), cloud_a);
  DepthToPoints().convert(b.view(), cloud_b);
  GmmFitter reused;
  std::vector<GaussianComponent> first;
  std::vector<GaussianComponent> other;
  std::vector<GaussianComponent> again;
  reused.fit(cloud_a, first);
  reused.fit(cloud_b, other);
  reused.fit(cloud_a, again);
  ASSERT_EQ(first.size(), again.size());
  for (std::size_t j = 0; j < first.size(); ++j) {
    EXPECT_EQ(first[j].mean_W, again[j].mean_W);
    EXPECT_EQ(first[j].covariance, again[j].covariance);
    EXPECT_EQ(first[j].support, again[j].support);
    EXPECT_EQ(first[j].in_range, again[j].in_range);
  }
}

TEST(GmmFitter, FrameWithNanPointsFitsTheRest) {
  const testing::TestFrame frame = testing::warehouseTestFrame(64, 48, 9.0F);
  PointCloud cloud;
  DepthToPoints().convert(frame.view(), cloud);
  PointCloud dirty = cloud;
  const std::size_t in_range_before = cloud.countInRange();
  for (std::size_t i = 0; i < dirty.size(); i += 97) dirty.points_W[i].x() = std::numeric_limits<float>::quiet_NaN();
  GmmFitter fitter;
  std::vector<GaussianComponent> out;
  const GmmFitter::FrameStats stats = fitter.fit(dirty, out);
  EXPECT_GT(stats.in_range.skipped_non_finite + stats.out_of_range.skipped_non_finite, 0U);
  EXPECT_EQ(stats.in_range.points + stats.in_range.skipped_non_finite, in_range_before);
  EXPECT_EQ(stats.out_of_range.points + stats.out_of_range.skipped_non_finite, cloud.size() - in_range_before);
  for (const GaussianComponent& c : out) EXPECT_TRUE(c.mean_W.allFinite() && c.covariance.allFinite());
}

TEST(GmmFitter, ConfigValidation) {
  GmmFitter::Config config;
  config::Issues ok;
  config.validate(ok);
  EXPECT_TRUE(ok.empty());
  config.points_per_component = 0;
  config.covariance_floor_m2 = 0.0;
  config.neighbourhood_sigma = 1.0;
  config::Issues bad;
  config.validate(bad);
  EXPECT_EQ(bad.all().size(), 3U);
}

}  // namespace
}  // namespace murmur::mapping
