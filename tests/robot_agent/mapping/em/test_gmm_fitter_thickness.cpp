// The thickness bound of EM's initialisation: a bar 1 m in front of a wall, few enough points
// for one component (J = 1), is one thick blob without the bound, and with it components that
// each hold one of the two: none of them is thick, none has its mean between them.
#include <cmath>
#include <initializer_list>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "robot_agent/mapping/em/gmm_fitter.h"

namespace murmur::mapping {
namespace {

constexpr int kBarPoints = 60;    // a 0.1 x 0.1 x 2 m upright at x = 0
constexpr int kWallPoints = 200;  // a 4 x 2 m wall at x = 1
constexpr double kBoundM = 0.05;  // std of the bar across: 0.1 / sqrt(12) = 0.029 m
constexpr double kNearM = 0.1;    // a mean this close to x = 0 or 1 belongs to that structure

/// Uprights at x = 0 (at y = 1.5 k for k in `at_y`, kBarPoints each), then the wall.
std::vector<Eigen::Vector3f> barsAndWall(std::initializer_list<int> at_y) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.5F, 0.5F);
  std::vector<Eigen::Vector3f> points;
  for (const int k : at_y)
    for (int i = 0; i < kBarPoints; ++i) points.emplace_back(0.1F * u(rng), 1.5F * k + 0.1F * u(rng), 1.0F + 2.0F * u(rng));
  for (int i = 0; i < kWallPoints; ++i) points.emplace_back(1.0F, 4.0F * u(rng), 1.0F + 2.0F * u(rng));
  return points;
}

std::vector<Eigen::Vector3f> barAndWall() { return barsAndWall({0}); }

double thinnestStd(const GaussianComponent& c) {
  return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c.covariance.cast<double>()).eigenvalues()[0]);
}

bool between(const GaussianComponent& c) { return c.mean_W.x() > kNearM && c.mean_W.x() < 1.0 - kNearM; }

GmmFitter::Config bounded() {
  GmmFitter::Config c;
  c.max_thickness_m = kBoundM;
  return c;
}

GmmFitter::Config unbounded() {
  GmmFitter::Config c;
  c.max_thickness_m = 0.0;
  return c;
}

TEST(GmmFitterThickness, WithoutTheBoundABarAndTheWallBehindItAreOneThickComponent) {
  GmmFitter fitter(unbounded());
  const std::vector<GaussianComponent> initial = fitter.initialMixture(barAndWall(), {});
  ASSERT_EQ(initial.size(), 1U);
  EXPECT_GT(thinnestStd(initial[0]), 0.3);
  EXPECT_TRUE(between(initial[0]));
}

TEST(GmmFitterThickness, UnderTheBoundEveryInitialGroupHoldsOneStructureAndIsThin) {
  GmmFitter fitter(bounded());
  const std::vector<GaussianComponent> initial = fitter.initialMixture(barAndWall(), {});
  ASSERT_EQ(initial.size(), 2U);  // cut once, at the gap: the bar and the wall
  double bar_support = 0.0, total = 0.0;
  for (const GaussianComponent& c : initial) {
    EXPECT_FALSE(between(c)) << c.mean_W.transpose();
    const bool small = c.support < 2.0F * static_cast<float>(bounded().thickness_min_half_points);
    EXPECT_TRUE(small || thinnestStd(c) <= kBoundM) << "std " << thinnestStd(c) << " support " << c.support;
    if (c.mean_W.x() < kNearM) bar_support += c.support;
    total += c.support;
  }
  // Every point is in exactly one group, and the groups near the bar hold exactly its points.
  EXPECT_EQ(total, kBarPoints + kWallPoints);
  EXPECT_EQ(bar_support, kBarPoints);
}

// An end frame: three uprights before the wall, J = 2 (380 points): after the median split
// no group holds points of an upright and of the wall.
TEST(GmmFitterThickness, UprightsOfAFrameBeforeAWallEachEndUpApartFromIt) {
  const std::vector<Eigen::Vector3f> points = barsAndWall({-1, 0, 1});
  GmmFitter fitter(bounded());
  const std::vector<GaussianComponent> initial = fitter.initialMixture(points, {});
  double bar_support = 0.0;
  for (const GaussianComponent& c : initial) {
    EXPECT_FALSE(between(c)) << c.mean_W.transpose();
    if (c.mean_W.x() < kNearM) bar_support += c.support;
  }
  EXPECT_EQ(bar_support, 3 * kBarPoints);
  GmmFitter plain(unbounded());
  int mixed = 0;
  for (const GaussianComponent& c : plain.initialMixture(points, {})) mixed += between(c) ? 1 : 0;
  EXPECT_GT(mixed, 0);  // the case is one the bound changes
}

TEST(GmmFitterThickness, EmFromThoseGroupsKeepsTheBarApartFromTheWall) {
  const std::vector<Eigen::Vector3f> points = barAndWall();
  std::vector<GaussianComponent> free_fit, thin_fit;
  GmmFitter free_fitter(unbounded());
  free_fitter.fitPoints(points, {}, Eigen::Vector3f(-3.0F, 0.0F, 1.0F), true, free_fit);
  GmmFitter thin_fitter(bounded());
  thin_fitter.fitPoints(points, {}, Eigen::Vector3f(-3.0F, 0.0F, 1.0F), true, thin_fit);
  ASSERT_EQ(free_fit.size(), 1U);
  EXPECT_TRUE(between(free_fit[0]));
  ASSERT_GE(thin_fit.size(), 2U);
  double bar_support = 0.0;
  for (const GaussianComponent& c : thin_fit) {
    EXPECT_FALSE(between(c)) << c.mean_W.transpose();
    if (c.mean_W.x() < kNearM) bar_support += c.support;
  }
  EXPECT_NEAR(bar_support, kBarPoints, 1.0);  // responsibilities: the bar's points, up to tails
}

TEST(GmmFitterThickness, NoReturnEndsAreNotBounded) {
  GmmFitter fitter(bounded());
  EXPECT_EQ(fitter.initialMixture(barAndWall(), {}, false).size(), 1U);
  std::vector<GaussianComponent> out;
  fitter.fitPoints(barAndWall(), {}, Eigen::Vector3f::Zero(), false, out);
  EXPECT_EQ(out.size(), 1U);
}

TEST(GmmFitterThickness, ConfigValidation) {
  GmmFitter::Config negative;
  negative.max_thickness_m = -0.1;
  config::Issues issues;
  negative.validate(issues);
  EXPECT_FALSE(issues.empty());
  GmmFitter::Config few;
  few.thickness_min_half_points = 0;
  config::Issues more;
  few.validate(more);
  EXPECT_FALSE(more.empty());
}

}  // namespace
}  // namespace murmur::mapping
