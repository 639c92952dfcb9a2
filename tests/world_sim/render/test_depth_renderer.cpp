#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "world_sim/render/depth_renderer.h"
#include "world_sim/scene/primitives.h"

namespace murmur::render {
namespace {

constexpr double kDepthTolMm = 2.0;     // 1 mm quantisation plus float ray arithmetic
constexpr double kRangeEdgeM = 0.005;   // pixels this close to max range may fall either side
const Eigen::Vector3d kRoomLo(-3.0, -2.0, 0.0), kRoomHi(3.0, 2.0, 3.0);

scene::TriangleMesh room() {
  scene::TriangleMesh mesh = scene::makeBox(kRoomHi - kRoomLo);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = 0.5 * (kRoomLo + kRoomHi);
  mesh.transform(T);
  return mesh;
}

/// Oracle: distance along d (with z_C = 1, so it is the depth) to the inside of the room.
double analyticDepth(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0.0) t = std::min(t, (kRoomHi[a] - o[a]) / d[a]);
    if (d[a] < 0.0) t = std::min(t, (kRoomLo[a] - o[a]) / d[a]);
  }
  return t;
}

Eigen::Isometry3d cameraPose() {
  const Eigen::Isometry3d T_W_B = bodyPose({0.3, -0.2, 1.1}, 0.4);
  return T_W_B * forwardCameraMount({0.1, 0.0, 0.05}, 10.0 * M_PI / 180.0);
}

void expectAnalytic(const CameraModel& cam, const Eigen::Isometry3d& T_W_C, const std::vector<std::uint16_t>& img) {
  int checked = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const double z = analyticDepth(T_W_C.translation(), T_W_C.linear() * cam.ray_C(u, v));
      const std::uint16_t got = img[static_cast<std::size_t>(v * cam.width + u)];
      if (std::abs(z - cam.max_range_m) < kRangeEdgeM) continue;
      if (z > cam.max_range_m) {
        ASSERT_EQ(got, 0) << "u=" << u << " v=" << v;
      } else {
        ASSERT_NEAR(got, z * 1000.0, kDepthTolMm) << "u=" << u << " v=" << v;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, cam.width * cam.height * 9 / 10);
}

struct Variant {
  int threads;
  int packet_size;
};

void PrintTo(const Variant& v, std::ostream* os) { *os << v.packet_size << "-ray packets, " << v.threads << " threads"; }

class BoxRoom : public ::testing::TestWithParam<Variant> {};

TEST_P(BoxRoom, EveryPixelMatchesAnalyticDepth) {
  DepthRenderer::Config config;
  config.threads = GetParam().threads;
  config.packet_size = GetParam().packet_size;
  config.robust = GetParam().threads == 2;
  const DepthRenderer renderer(room(), config);
  // Odd size and non-multiple of the tile: exercises the masked lanes at the borders.
  CameraModel cam = CameraModel::fromFov(157, 119, 1.5, 20.0);
  std::vector<std::uint16_t> img(cam.pixelCount());
  renderer.render(cam, cameraPose(), img);
  expectAnalytic(cam, cameraPose(), img);
  renderer.renderSingleRay(cam, cameraPose(), img);
  expectAnalytic(cam, cameraPose(), img);
}

TEST_P(BoxRoom, BeyondMaxRangeIsZero) {
  DepthRenderer::Config config;
  config.threads = GetParam().threads;
  config.packet_size = GetParam().packet_size;
  const DepthRenderer renderer(room(), config);
  CameraModel cam = CameraModel::fromFov(160, 120, 1.5, 2.5);
  std::vector<std::uint16_t> img(cam.pixelCount());
  renderer.render(cam, cameraPose(), img);
  expectAnalytic(cam, cameraPose(), img);
  int zeros = 0;
  for (std::uint16_t d : img) zeros += d == 0 ? 1 : 0;
  EXPECT_GT(zeros, 100);  // the far wall is beyond 2.5 m
}

INSTANTIATE_TEST_SUITE_P(Packets, BoxRoom,
                         ::testing::Values(Variant{1, 8}, Variant{2, 8}, Variant{1, 16}, Variant{2, 16}),
                         [](const ::testing::TestParamInfo<Variant>& param_info) {
                           return "packet" + std::to_string(param_info.param.packet_size) + "_threads" +
                                  std::to_string(param_info.param.threads);
                         });

TEST(DepthRenderer, PrincipalPointLooksAlongAxisAndImageAxesAreRightAndDown) {
  // Camera at (0, 0, 1.5) looking along +x (body yaw 0): right is -y, down is -z in W.
  scene::TriangleMesh mesh = room();
  const auto marker = [&](const Eigen::Vector3d& c) {
    scene::TriangleMesh box = scene::makeBox(Eigen::Vector3d::Constant(0.2));
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = c;
    mesh.append(box, T);
  };
  marker({2.0, 0.0, 1.5});   // on the optical axis, front face at x = 1.9
  marker({2.0, -1.0, 1.5});  // to the right
  marker({2.0, 0.0, 0.8});   // below
  const DepthRenderer renderer(mesh, {});
  CameraModel cam = CameraModel::fromFov(161, 121, 1.6, 10.0);
  cam.cx = 80.5;  // pixel (80, 60) has ray (0, 0, 1)
  cam.cy = 60.5;
  EXPECT_TRUE(cam.ray_C(80, 60).isApprox(Eigen::Vector3d::UnitZ()));
  const Eigen::Isometry3d T_W_C = bodyPose({0.0, 0.0, 1.5}, 0.0) * forwardCameraMount(Eigen::Vector3d::Zero(), 0.0);
  std::vector<std::uint16_t> img(cam.pixelCount());
  renderer.render(cam, T_W_C, img);
  const auto at = [&](double u, double v) {
    return img[static_cast<std::size_t>(std::lround(v - 0.5)) * 161 + static_cast<std::size_t>(std::lround(u - 0.5))];
  };
  EXPECT_NEAR(at(80.5, 60.5), 1900.0, kDepthTolMm);
  const double du = cam.fx * 1.0 / 1.9, dv = cam.fy * 0.7 / 1.9;
  EXPECT_NEAR(at(80.5 + du, 60.5), 1900.0, kDepthTolMm);  // right marker at +u
  EXPECT_NEAR(at(80.5 - du, 60.5), 3000.0, kDepthTolMm);  // mirror image: the far wall
  EXPECT_NEAR(at(80.5, 60.5 + dv), 1900.0, kDepthTolMm);  // lower marker at +v
  EXPECT_GT(at(80.5, 60.5 - dv), 2500);                   // above: far wall
}

TEST(DepthRenderer, NoiseIsSeededAndHasTheModelledSpread) {
  DepthRenderer::Config config;
  config.noise.enabled = true;
  config.noise.sigma_a_m = 0.002;
  config.noise.sigma_b_per_m = 0.002;
  config.noise.dropout_probability = 0.1;
  config.threads = 2;
  const DepthRenderer renderer(room(), config);
  config.threads = 1;
  const DepthRenderer single(room(), config);
  const CameraModel cam = CameraModel::fromFov(160, 120, 1.0, 10.0);
  // Facing the +x wall squarely from 3 m: every pixel has z = 3.
  const Eigen::Isometry3d T_W_C = bodyPose({0.0, 0.0, 1.5}, 0.0) * forwardCameraMount(Eigen::Vector3d::Zero(), 0.0);
  std::vector<std::uint16_t> a(cam.pixelCount()), b(cam.pixelCount()), c(cam.pixelCount());
  renderer.render(cam, T_W_C, a, 7);
  single.render(cam, T_W_C, b, 7);
  renderer.render(cam, T_W_C, c, 8);
  EXPECT_EQ(a, b);  // independent of the thread count
  EXPECT_NE(a, c);
  double sum = 0.0, sum2 = 0.0;
  int n = 0, dropped = 0;
  for (std::uint16_t d : a) {
    if (d == 0) { ++dropped; continue; }
    const double e = d / 1000.0 - 3.0;
    sum += e;
    sum2 += e * e;
    ++n;
  }
  const double sigma = 0.002 + 0.002 * 9.0;
  const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4.0 * sigma / std::sqrt(n));
  EXPECT_NEAR(stddev, sigma, 0.05 * sigma);
  const double p = static_cast<double>(dropped) / static_cast<double>(a.size());
  EXPECT_NEAR(p, 0.1, 4.0 * std::sqrt(0.1 * 0.9 / static_cast<double>(a.size())));
}

TEST(DepthRenderer, NoCracksAlongSharedEdgesOfATessellatedFloor) {
  // A closed room whose floor is 400 small tiles: every ray must return (no leaks through edges).
  scene::TriangleMesh mesh = room();
  for (int i = -10; i < 10; ++i) {
    for (int j = -10; j < 10; ++j) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = Eigen::Vector3d(0.2 * i + 0.1, 0.2 * j + 0.1, 0.5);
      mesh.append(scene::makePlane(Eigen::Vector3d::UnitZ(), {0.2, 0.2}), T);
    }
  }
  for (bool robust : {false, true}) {
    DepthRenderer::Config config;
    config.robust = robust;
    const DepthRenderer renderer(mesh, config);
    const CameraModel cam = CameraModel::fromFov(80, 60, 1.5, 20.0);
    std::vector<std::uint16_t> img(cam.pixelCount());
    std::uint64_t s = 1;
    int misses = 0;
    for (int k = 0; k < 60; ++k) {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      const double a = static_cast<double>(s >> 40) / (1 << 24), b = static_cast<double>((s >> 16) & 0xffffff) / (1 << 24);
      const Eigen::Isometry3d T_W_C = bodyPose({a * 3 - 1.5, b * 2 - 1.0, 0.8 + a}, k * 0.37) *
                                      forwardCameraMount(Eigen::Vector3d::Zero(), (b - 0.3) * 2.0);
      renderer.render(cam, T_W_C, img);
      for (std::uint16_t d : img) misses += d == 0 ? 1 : 0;
    }
    EXPECT_EQ(misses, 0) << "robust " << robust;
  }
}

TEST(DepthRenderer, CastRayReturnsDistance) {
  const DepthRenderer renderer(room(), {});
  const auto d = renderer.castRay({0.0, 0.0, 1.0}, {0.0, 0.0, -1.0}, 10.0);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, 1.0, 1e-5);
  EXPECT_FALSE(renderer.castRay({0.0, 0.0, 1.0}, {0.0, 0.0, -1.0}, 0.5).has_value());
}

TEST(CameraModel, MountIsForwardFacingAndPitchTiltsDown) {
  constexpr double kTol = 1e-12;
  const Eigen::Matrix3d level = forwardCameraMount(Eigen::Vector3d::Zero(), 0.0).linear();
  EXPECT_LT((level * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), kTol);   // forward = x_B
  EXPECT_LT((level * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitY()).norm(), kTol);   // right = -y_B
  EXPECT_LT((level * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitZ()).norm(), kTol);   // down = -z_B
  const Eigen::Vector3d axis_B = forwardCameraMount(Eigen::Vector3d::Zero(), 0.5).linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(axis_B.x(), std::cos(0.5), kTol);
  EXPECT_NEAR(axis_B.z(), -std::sin(0.5), kTol);
}

TEST(CameraModel, ConfigIntrinsicsAndValidation) {
  CameraModel::Config config;
  config.width = 320;
  config.hfov_deg = 90.0;
  const CameraModel cam = CameraModel::fromConfig(config);
  EXPECT_NEAR(cam.fx, 160.0, 1e-9);
  EXPECT_NEAR(cam.cx, 160.0, 1e-9);
  murmur::config::Issues issues;
  config.validate(issues);
  EXPECT_TRUE(issues.empty());
  config.max_range_m = 100.0;
  config.validate(issues);
  EXPECT_FALSE(issues.empty());
}

}  // namespace
}  // namespace murmur::render
