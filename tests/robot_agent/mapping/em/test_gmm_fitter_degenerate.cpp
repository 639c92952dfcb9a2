#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "robot_agent/mapping/em/gmm_fitter.h"

namespace murmur::mapping {
namespace {

constexpr double kFloorM2 = 1e-4;       // GmmFitter::Config default covariance floor
constexpr double kFloorRelTol = 1e-3;   // floored eigenvalues equal the floor up to float rounding
constexpr double kFloatRelEps = 1e-6;   // float covariance entries: a few ulps of the largest

void expectWellFormed(const std::vector<GaussianComponent>& components) {
  for (const GaussianComponent& c : components) {
    EXPECT_TRUE(c.mean_W.allFinite());
    EXPECT_TRUE(c.covariance.allFinite());
    EXPECT_TRUE(std::isfinite(c.support) && c.support > 0.0F);
    EXPECT_TRUE(c.covariance.isApprox(c.covariance.transpose()));
    const Eigen::Vector3d lambda =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c.covariance.cast<double>()).eigenvalues();
    // Float storage of a covariance with a large eigenvalue blurs the small ones by ~1e-6 of it.
    EXPECT_GE(lambda.minCoeff(), kFloorM2 * (1.0 - kFloorRelTol) - kFloatRelEps * lambda.maxCoeff());
    EXPECT_GT(lambda.minCoeff(), 0.0);
  }
}

TEST(GmmFitterDegenerate, NoPointsGiveNoComponent) {
  GmmFitter fitter;
  std::vector<GaussianComponent> out;
  const GmmFitter::Stats s = fitter.fitPoints({}, {}, Eigen::Vector3f::Zero(), true, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(s.points, 0U);
  EXPECT_EQ(s.iterations, 0);
  PointCloud empty;
  const GmmFitter::FrameStats fs = fitter.fit(empty, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(fs.in_range.components + fs.out_of_range.components, 0);
}

TEST(GmmFitterDegenerate, OnePointGivesOneFlooredComponent) {
  GmmFitter fitter;
  std::vector<GaussianComponent> out;
  const std::vector<Eigen::Vector3f> points = {Eigen::Vector3f(1, 2, 3)};
  fitter.fitPoints(points, {}, Eigen::Vector3f::Zero(), false, out);
  ASSERT_EQ(out.size(), 1U);
  expectWellFormed(out);
  EXPECT_TRUE(out[0].mean_W.isApprox(points[0]));
  EXPECT_TRUE(out[0].covariance.cast<double>().isApprox(kFloorM2 * Eigen::Matrix3d::Identity(), 1e-4));
  EXPECT_FLOAT_EQ(out[0].support, 1.0F);
  EXPECT_FALSE(out[0].in_range);
}

TEST(GmmFitterDegenerate, IdenticalPointsGiveFlooredComponentsAtThePoint) {
  GmmFitter fitter;
  std::vector<GaussianComponent> out;
  const std::vector<Eigen::Vector3f> points(500, Eigen::Vector3f(-4, 0.5, 7));
  std::vector<PixelIndex> pixels(points.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = {static_cast<std::uint16_t>(i % 25), static_cast<std::uint16_t>(i / 25)};
  const GmmFitter::Stats s = fitter.fitPoints(points, pixels, Eigen::Vector3f::Zero(), true, out);
  ASSERT_EQ(out.size(), 3U);  // J = 500 / 160
  expectWellFormed(out);
  double support = 0;
  for (const GaussianComponent& c : out) {
    EXPECT_TRUE(c.mean_W.isApprox(points[0]));
    support += c.support;
  }
  EXPECT_NEAR(support, 500.0, 1e-3);
  EXPECT_TRUE(std::isfinite(s.mean_log_likelihood));
}

TEST(GmmFitterDegenerate, CollinearPointsGiveALineWithFlooredWidth) {
  GmmFitter fitter;
  std::vector<GaussianComponent> out;
  std::vector<Eigen::Vector3f> points;
  const Eigen::Vector3f dir = Eigen::Vector3f(1, 2, -0.5).normalized();
  for (int i = 0; i < 1000; ++i) points.push_back(Eigen::Vector3f(3, 1, 0) + 0.01F * static_cast<float>(i) * dir);
  fitter.fitPoints(points, {}, Eigen::Vector3f::Zero(), true, out);
  ASSERT_EQ(out.size(), 6U);  // J = 1000 / 160
  expectWellFormed(out);
  for (const GaussianComponent& c : out) {
    const Eigen::Vector3d lambda =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c.covariance.cast<double>()).eigenvalues();
    EXPECT_NEAR(lambda[0], kFloorM2, kFloorRelTol * kFloorM2);
    EXPECT_NEAR(lambda[1], kFloorM2, kFloorRelTol * kFloorM2);
    EXPECT_GT(lambda[2], 10 * kFloorM2);  // spread along the line
  }
}

TEST(GmmFitterDegenerate, NonFinitePointsAreSkipped) {
  std::mt19937 rng(3);
  std::normal_distribution<float> normal(0.0F, 0.3F);
  std::vector<Eigen::Vector3f> clean;
  for (int i = 0; i < 800; ++i) clean.emplace_back(normal(rng), normal(rng), 2.0F + normal(rng));
  std::vector<Eigen::Vector3f> dirty = clean;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  dirty.insert(dirty.begin() + 10, Eigen::Vector3f(nan, 0, 0));
  dirty.insert(dirty.begin() + 300, Eigen::Vector3f(0, inf, 0));
  dirty.push_back(Eigen::Vector3f(nan, nan, nan));
  GmmFitter fitter;
  std::vector<GaussianComponent> a;
  std::vector<GaussianComponent> b;
  fitter.fitPoints(clean, {}, Eigen::Vector3f::Zero(), true, a);
  const GmmFitter::Stats s = fitter.fitPoints(dirty, {}, Eigen::Vector3f::Zero(), true, b);
  EXPECT_EQ(s.skipped_non_finite, 3U);
  EXPECT_EQ(s.points, clean.size());
  ASSERT_EQ(a.size(), b.size());
  expectWellFormed(b);
  for (std::size_t j = 0; j < a.size(); ++j) EXPECT_TRUE(a[j].mean_W.isApprox(b[j].mean_W, 1e-5F));
}

TEST(GmmFitterDegenerate, AllNonFinitePointsGiveNoComponent) {
  GmmFitter fitter;
  std::vector<GaussianComponent> out;
  const std::vector<Eigen::Vector3f> points(200, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const GmmFitter::Stats s = fitter.fitPoints(points, {}, Eigen::Vector3f::Zero(), true, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(s.skipped_non_finite, 200U);
}

TEST(GmmFitterDegenerate, AbsurdCoordinatesAreSkippedLikeNan) {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 400; ++i) points.emplace_back(0.01F * static_cast<float>(i % 20), 0.01F * static_cast<float>(i / 20), 3.0F);
  points.emplace_back(1e30F, 0.0F, 0.0F);
  points.emplace_back(0.0F, -2e7F, 0.0F);
  GmmFitter fitter;
  std::vector<GaussianComponent> out;
  const GmmFitter::Stats s = fitter.fitPoints(points, {}, Eigen::Vector3f::Zero(), true, out);
  EXPECT_EQ(s.skipped_non_finite, 2U);
  EXPECT_EQ(out.size(), 2U);  // J = 400 / 160
  expectWellFormed(out);
}

TEST(GmmFitterDegenerate, TwoFarClustersAndAnOutlierStayFinite) {
  // Far-apart clusters put most grid cells out of every k-sigma box; the outlier is in none.
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 160; ++i) points.emplace_back(0.001F * static_cast<float>(i % 7), 0, 0);
  for (int i = 0; i < 160; ++i) points.emplace_back(500.0F, 0.001F * static_cast<float>(i % 5), 0);
  points.emplace_back(250.0F, 300.0F, -40.0F);
  GmmFitter fitter;
  std::vector<GaussianComponent> out;
  const GmmFitter::Stats s = fitter.fitPoints(points, {}, Eigen::Vector3f::Zero(), true, out);
  EXPECT_EQ(s.initial_components, 2);
  expectWellFormed(out);
  EXPECT_TRUE(std::isfinite(s.mean_log_likelihood));
}

}  // namespace
}  // namespace murmur::mapping
