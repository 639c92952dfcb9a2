#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "monitor/team/team_map_view.h"

namespace murmur::monitor {
namespace {

constexpr double kTol = 1e-3;  // the JSON rounds to millimetres

MapEllipse rotated(std::uint64_t id, double angle_rad, double sx_m, double sy_m) {
  // Oracle: Sigma = R diag(sx^2, sy^2) R^T, the x-y block of a 3D covariance.
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(angle_rad).toRotationMatrix();
  const Eigen::Matrix2d S = R * Eigen::Vector2d(sx_m * sx_m, sy_m * sy_m).asDiagonal() * R.transpose();
  MapEllipse e;
  e.id = id;
  e.robot = 1;
  e.mean_W = Eigen::Vector3d(3.0, 4.0, 1.0);
  e.cov_W = Eigen::Matrix3d::Identity() * 0.01;
  e.cov_W.topLeftCorner<2, 2>() = S;
  return e;
}

/// A large component tilted out of the x-y plane (a slanted surface): Sigma = R diag(s^2) R^T
/// with R about a skew axis, standard deviations 1.5, 0.6 and 0.05 m.
MapEllipse tilted() {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  MapEllipse c;
  c.id = 1;
  c.robot = 2;
  c.mean_W = Eigen::Vector3d(10.0, -3.0, 2.0);
  c.cov_W = R * Eigen::Vector3d(1.5 * 1.5, 0.6 * 0.6, 0.05 * 0.05).asDiagonal() * R.transpose();
  return c;
}

TEST(TeamMapView, EllipseAxesAndAngleFromTheCovariance) {
  TeamMapView view;  // 2 sigma
  ASSERT_TRUE(view.addComponent(rotated(1, 0.5, 0.4, 0.1)));
  const nlohmann::json j = view.ellipsesJson(0, 10);
  const auto& e = j["ellipses"][0];
  EXPECT_NEAR(e[1].get<double>(), 3.0, kTol);
  EXPECT_NEAR(e[3].get<double>(), 0.8, kTol);
  EXPECT_NEAR(e[4].get<double>(), 0.2, kTol);
  // The major axis is defined up to its sign.
  const double angle = e[5].get<double>();
  EXPECT_NEAR(std::sin(2 * angle), std::sin(1.0), 2 * kTol);
  EXPECT_NEAR(std::cos(2 * angle), std::cos(1.0), 2 * kTol);
}

TEST(TeamMapView, DrawnEllipseIsTheTwoSigmaContourOfTheTopDownMarginal) {
  // A large component tilted out of the x-y plane (a slanted surface): Sigma = R diag(s^2) R^T
  // with R about a skew axis, so z mixes into x and y. Its top-down shadow at 2 sigma is the set
  // p with (p - mu)^T Sigma_xy^-1 (p - mu) = 4, centred on the mean: no offset along x.
  const MapEllipse c = tilted();
  TeamMapView view;
  ASSERT_TRUE(view.addComponent(c));
  const auto e = view.ellipsesJson(0, 1)["ellipses"][0];
  const Eigen::Vector2d centre(e[1].get<double>(), e[2].get<double>());
  EXPECT_NEAR((centre - c.mean_W.head<2>()).norm(), 0.0, kTol);
  const Eigen::Matrix2d info = c.cov_W.topLeftCorner<2, 2>().inverse();
  const double a = e[3].get<double>(), b = e[4].get<double>(), angle = e[5].get<double>();
  const Eigen::Vector2d u(std::cos(angle), std::sin(angle)), v(-std::sin(angle), std::cos(angle));
  constexpr double kMahalanobisTol = 0.01;  // mm rounding of a, b and the angle
  for (int k = 0; k < 64; ++k) {
    const double t = 2.0 * M_PI * k / 64.0;
    const Eigen::Vector2d d = a * std::cos(t) * u + b * std::sin(t) * v;  // as the canvas draws it, about the centre
    EXPECT_NEAR(std::sqrt(d.dot(info * d)), 2.0, kMahalanobisTol) << "t = " << t;
  }
}

TEST(TeamMapView, EllipsoidIsTheTwoSigmaSurfaceOfTheComponent) {
  // The same tilted component in 3D: the unit sphere scaled by (a, b, c) and rotated by q must
  // land on the 2-sigma surface, (p - mu)^T Sigma^-1 (p - mu) = 4, at every direction.
  const MapEllipse c = tilted();
  TeamMapView view;
  ASSERT_TRUE(view.addComponent(c));
  const nlohmann::json page = view.ellipsoidsJson(0, 10);
  ASSERT_EQ(page["total"].get<std::size_t>(), 1U);
  const auto e = page["ellipsoids"][0];
  EXPECT_EQ(e[0].get<int>(), 2);
  const Eigen::Vector3d centre(e[1].get<double>(), e[2].get<double>(), e[3].get<double>());
  EXPECT_NEAR((centre - c.mean_W).norm(), 0.0, kTol);
  // Semi-axes ascending: 2 x (0.05, 0.6, 1.5).
  EXPECT_NEAR(e[4].get<double>(), 0.1, kTol);
  EXPECT_NEAR(e[5].get<double>(), 1.2, kTol);
  EXPECT_NEAR(e[6].get<double>(), 3.0, kTol);
  const Eigen::Quaterniond q(e[10].get<double>(), e[7].get<double>(), e[8].get<double>(), e[9].get<double>());
  EXPECT_NEAR(q.norm(), 1.0, 1e-3);
  const Eigen::Matrix3d M = q.normalized().toRotationMatrix() *
                            Eigen::Vector3d(e[4].get<double>(), e[5].get<double>(), e[6].get<double>()).asDiagonal();
  const Eigen::Matrix3d info = c.cov_W.inverse();
  constexpr double kMahalanobisTol = 0.02;  // mm rounding of the axes, 1e-4 of the quaternion
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) {
      const double theta = M_PI * (i + 0.5) / 12.0, phi = 2.0 * M_PI * j / 12.0;
      const Eigen::Vector3d unit(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      const Eigen::Vector3d d = M * unit;
      EXPECT_NEAR(std::sqrt(d.dot(info * d)), 2.0, kMahalanobisTol) << theta << " " << phi;
    }
}

TEST(TeamMapView, EllipsoidsFollowTheEllipsesOneForOne) {
  TeamMapView view;
  for (std::uint64_t i = 0; i < 25; ++i) view.addComponent(rotated(i, 0.1 * static_cast<double>(i), 0.2, 0.1));
  view.addComponent(rotated(3, 0.0, 0.2, 0.1));  // a repeat: neither list grows
  const nlohmann::json ellipses = view.ellipsesJson(0, 100), ellipsoids = view.ellipsoidsJson(0, 100);
  ASSERT_EQ(ellipsoids["total"], ellipses["total"]);
  ASSERT_EQ(ellipsoids["ellipsoids"].size(), 25U);
  const nlohmann::json later = view.ellipsoidsJson(20, 100);
  EXPECT_EQ(later["next"].get<std::size_t>(), 25U);
  ASSERT_EQ(later["ellipsoids"].size(), 5U);
  EXPECT_NEAR(later["ellipsoids"][0][1].get<double>(), ellipses["ellipses"][20][1].get<double>(), kTol);
}

TEST(TeamMapView, DuplicatesAndFreeSpaceComponentsAreNotDrawn) {
  TeamMapView view;
  EXPECT_TRUE(view.addComponent(rotated(1, 0.0, 0.2, 0.1)));
  EXPECT_FALSE(view.addComponent(rotated(1, 0.0, 0.2, 0.1)));
  MapEllipse free_space = rotated(2, 0.0, 0.2, 0.1);
  free_space.in_range = false;
  EXPECT_FALSE(view.addComponent(free_space));
  EXPECT_EQ(view.ellipseCount(), 1U);
}

TEST(TeamMapView, IncrementalFetchAndViews) {
  TeamMapView view;
  for (std::uint64_t i = 0; i < 25; ++i) view.addComponent(rotated(i, 0.0, 0.2, 0.1));
  const nlohmann::json first = view.ellipsesJson(0, 10);
  EXPECT_EQ(first["next"], 10);
  EXPECT_EQ(first["total"], 25);
  const nlohmann::json rest = view.ellipsesJson(first["next"].get<std::size_t>(), 100);
  EXPECT_EQ(rest["ellipses"].size(), 15U);
  EXPECT_EQ(view.ellipsesJson(99, 10)["ellipses"].size(), 0U);

  view.upsertView({7, 2, Eigen::Vector3d(1, 2, 3), 0.5, 10.0});
  view.upsertView({7, 2, Eigen::Vector3d(1, 2, 3), 0.5, 4.0});  // re-evaluated
  view.upsertView({8, 2, Eigen::Vector3d(0, 0, 1), 0.0, 1.0});
  view.removeView(8);
  view.removeView(1234);
  ASSERT_EQ(view.viewCount(), 1U);
  EXPECT_DOUBLE_EQ(view.viewsJson()[0][4].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(view.viewsJson()[0][5].get<double>(), 3.0);  // z
}

}  // namespace
}  // namespace murmur::monitor
