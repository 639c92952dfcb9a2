#include "robot_agent/mapping/frame/depth_to_points.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "tests/robot_agent/mapping/frame/synthetic_depth_scene.h"

namespace murmur::mapping {
namespace {

constexpr float kGeometryTolM = 1e-4F;     // float arithmetic on metre-scale coordinates
constexpr double kSurfaceTolM = 1.5e-3;    // 1 mm depth quantisation, stretched along oblique rays

testing::TestFrame constantFrame(int w, int h, std::uint16_t depth_mm) {
  testing::TestFrame f;
  f.width = w;
  f.height = h;
  f.fx = 50.0F;
  f.fy = 40.0F;
  f.cx = 0.5F * static_cast<float>(w) + 1.0F;
  f.cy = 0.5F * static_cast<float>(h) - 2.0F;
  f.max_range_m = 8.0F;
  f.depth_mm.assign(static_cast<std::size_t>(w * h), depth_mm);
  return f;
}

Eigen::Isometry3d somePose() {
  Eigen::Isometry3d T = testing::cameraLookingAlong(Eigen::Vector3d(1.0, -2.0, 1.5), 0.7);
  return T;
}

TEST(DepthToPoints, PlaneAtKnownDepthGivesPointsExactlyOnThePlane) {
  const testing::TestFrame f = constantFrame(40, 30, 2500);
  const Eigen::Isometry3d T_W_C = somePose();
  PointCloud cloud;
  ASSERT_EQ(DepthToPoints().convert(f.view(T_W_C), cloud), DepthToPoints::Status::kOk);
  ASSERT_EQ(cloud.size(), 40U * 30U);
  EXPECT_EQ(cloud.countInRange(), cloud.size());
  EXPECT_TRUE(cloud.origin_W.isApprox(T_W_C.translation().cast<float>()));
  const Eigen::Vector3d normal_W = T_W_C.linear().col(2);  // the plane z_C = 2.5
  for (const Eigen::Vector3f& p : cloud.points_W) {
    const double z_C = normal_W.dot(p.cast<double>() - T_W_C.translation());
    EXPECT_NEAR(z_C, 2.5, kGeometryTolM);
  }
}

TEST(DepthToPoints, FollowsThePixelConvention) {
  const testing::TestFrame f = constantFrame(40, 30, 1000);
  const Eigen::Isometry3d T_W_C = somePose();
  PointCloud cloud;
  ASSERT_EQ(DepthToPoints().convert(f.view(T_W_C), cloud), DepthToPoints::Status::kOk);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const int u = cloud.pixels[i].u;
    const int v = cloud.pixels[i].v;
    EXPECT_EQ(i, static_cast<std::size_t>(v * 40 + u));  // row-major order kept
    const Eigen::Vector3d p_C = T_W_C.inverse() * cloud.points_W[i].cast<double>();
    EXPECT_NEAR(p_C.x(), (u + 0.5 - f.cx) / f.fx, kGeometryTolM);  // +u is +x_C (right)
    EXPECT_NEAR(p_C.y(), (v + 0.5 - f.cy) / f.fy, kGeometryTolM);  // +v is +y_C (down)
  }
}

TEST(DepthToPoints, PrincipalPointLooksAlongTheOpticalAxis) {
  testing::TestFrame f = constantFrame(41, 31, 3000);
  f.cx = 20.5F;  // pixel (20, 15) centre is the principal point
  f.cy = 15.5F;
  PointCloud cloud;
  ASSERT_EQ(DepthToPoints().convert(f.view(Eigen::Isometry3d::Identity()), cloud), DepthToPoints::Status::kOk);
  const Eigen::Vector3f p = cloud.points_W[15 * 41 + 20];
  EXPECT_NEAR(p.x(), 0.0F, kGeometryTolM);
  EXPECT_NEAR(p.y(), 0.0F, kGeometryTolM);
  EXPECT_NEAR(p.z(), 3.0F, kGeometryTolM);
}

TEST(DepthToPoints, NoReturnBeamsEndAtMaxRangeAlongTheirRay) {
  testing::TestFrame f = constantFrame(20, 10, 0);
  f.depth_mm[5] = 1200;  // one return
  const Eigen::Isometry3d T_W_C = somePose();
  PointCloud cloud;
  ASSERT_EQ(DepthToPoints().convert(f.view(T_W_C), cloud), DepthToPoints::Status::kOk);
  ASSERT_EQ(cloud.size(), 200U);
  EXPECT_EQ(cloud.countInRange(), 1U);
  EXPECT_EQ(cloud.in_range[5], 1);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.in_range[i]) continue;
    const Eigen::Vector3d p_C = T_W_C.inverse() * cloud.points_W[i].cast<double>();
    EXPECT_NEAR(p_C.norm(), f.max_range_m, kGeometryTolM * f.max_range_m);
    const Eigen::Vector3d ray_C((cloud.pixels[i].u + 0.5 - f.cx) / f.fx, (cloud.pixels[i].v + 0.5 - f.cy) / f.fy, 1);
    EXPECT_NEAR(p_C.normalized().dot(ray_C.normalized()), 1.0, 1e-6);
  }
}

TEST(DepthToPoints, DropsNoReturnBeamsAndNearReturnsOnRequest) {
  testing::TestFrame f = constantFrame(20, 10, 0);
  f.depth_mm[3] = 150;
  f.depth_mm[4] = 900;
  DepthToPoints::Config config;
  config.keep_no_return = false;
  config.min_depth_m = 0.2F;
  PointCloud cloud;
  ASSERT_EQ(DepthToPoints(config).convert(f.view(somePose()), cloud), DepthToPoints::Status::kOk);
  ASSERT_EQ(cloud.size(), 1U);
  EXPECT_EQ(cloud.pixels[0].u, 4);
}

TEST(DepthToPoints, StrideSubsamplesPixelsOnAGrid) {
  const testing::TestFrame f = constantFrame(41, 30, 2000);
  DepthToPoints::Config config;
  config.pixel_stride = 4;
  PointCloud cloud;
  ASSERT_EQ(DepthToPoints(config).convert(f.view(somePose()), cloud), DepthToPoints::Status::kOk);
  EXPECT_EQ(cloud.size(), 11U * 8U);
  for (const PixelIndex& px : cloud.pixels) {
    EXPECT_EQ(px.u % 4, 0);
    EXPECT_EQ(px.v % 4, 0);
  }
}

TEST(DepthToPoints, RejectsInconsistentFrames) {
  testing::TestFrame f = constantFrame(20, 10, 1000);
  PointCloud cloud;
  cloud.points_W.emplace_back(1, 2, 3);
  f.depth_mm.pop_back();
  EXPECT_EQ(DepthToPoints().convert(f.view(somePose()), cloud), DepthToPoints::Status::kBadFrame);
  EXPECT_EQ(cloud.size(), 0U);
  f = constantFrame(20, 10, 1000);
  f.fx = std::nanf("");
  EXPECT_EQ(DepthToPoints().convert(f.view(somePose()), cloud), DepthToPoints::Status::kBadFrame);
  f = constantFrame(20, 10, 1000);
  f.max_range_m = 0.0F;
  EXPECT_EQ(DepthToPoints().convert(f.view(somePose()), cloud), DepthToPoints::Status::kBadFrame);
}

TEST(DepthToPoints, FloatAndDoublePosesAgree) {
  const testing::TestFrame f = constantFrame(20, 10, 1700);
  PointCloud a;
  PointCloud b;
  DepthToPoints().convert(f.view(somePose()), a);
  DepthToPoints().convert(f.view(Eigen::Isometry3d(Eigen::Isometry3f(somePose().cast<float>()).cast<double>())), b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a.points_W[i].isApprox(b.points_W[i]));
}

TEST(DepthToPoints, SyntheticScenePointsLieOnTheSceneSurfaces) {
  const testing::SyntheticScene scene;
  const Eigen::Isometry3d T_W_C = testing::cameraLookingAlong(Eigen::Vector3d(2.0, 5.5, 1.6), 0.15);
  const testing::TestFrame f = testing::renderSyntheticFrame(scene, 64, 48, 90.0, 12.0F, T_W_C);
  PointCloud cloud;
  ASSERT_EQ(DepthToPoints().convert(f.view(T_W_C), cloud), DepthToPoints::Status::kOk);
  ASSERT_EQ(cloud.size(), 64U * 48U);
  std::size_t returns = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.points_W[i].cast<double>();
    const Eigen::Vector3d d = (p - T_W_C.translation()).normalized();
    const double range = (p - T_W_C.translation()).norm();
    const double t_hit = scene.intersect(T_W_C.translation(), d);  // unit direction: t is range
    if (cloud.in_range[i]) {
      ++returns;
      EXPECT_NEAR(range, t_hit, kSurfaceTolM * range);
    } else {
      EXPECT_GT(t_hit, 12.0 - 1e-3);  // nothing within max range along a no-return beam
      EXPECT_NEAR(range, 12.0, 1e-3);
    }
  }
  EXPECT_GT(returns, cloud.size() / 2);
  EXPECT_LT(returns, cloud.size());  // the far wall is beyond 12 m: some beams return nothing
}

TEST(DepthToPoints, ConfigValidation) {
  DepthToPoints::Config config;
  config::Issues ok;
  config.validate(ok);
  EXPECT_TRUE(ok.empty());
  config.pixel_stride = 0;
  config.min_depth_m = -1.0F;
  config::Issues bad;
  config.validate(bad);
  EXPECT_EQ(bad.all().size(), 2U);
}

}  // namespace
}  // namespace murmur::mapping
