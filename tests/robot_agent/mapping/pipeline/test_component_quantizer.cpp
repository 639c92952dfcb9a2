#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "robot_agent/mapping/gmm/gmm_store.h"
#include "robot_agent/mapping/pipeline/component_id_allocator.h"
#include "common/wire/map_wire.h"
#include "robot_agent/mapping/pipeline/component_quantizer.h"

namespace murmur::mapping {
namespace {

namespace cq = component_quantizer;

bool bitEqual(const GaussianComponent& a, const GaussianComponent& b) {
  return a.id == b.id && a.in_range == b.in_range && std::memcmp(&a.support, &b.support, sizeof(float)) == 0 &&
         std::memcmp(a.origin_W.data(), b.origin_W.data(), 3 * sizeof(float)) == 0 &&
         std::memcmp(a.mean_W.data(), b.mean_W.data(), 3 * sizeof(float)) == 0 &&
         std::memcmp(a.covariance.data(), b.covariance.data(), 9 * sizeof(float)) == 0;
}

// Random components like EM's: standard deviations 1 cm .. 2 m (anisotropy up to 200), random
// orientation, mean up to 30 m from an origin anywhere within 200 m.
GaussianComponent randomComponent(std::mt19937_64& rng, std::uint32_t counter, float min_sigma_m = 0.01F) {
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  std::uniform_real_distribution<float> log_sigma(std::log(min_sigma_m), std::log(2.0F));
  GaussianComponent c;
  c.id = ComponentId::make(3, 7, counter);
  c.support = 1.0F + 500.0F * (u(rng) + 1.0F);
  c.origin_W = Eigen::Vector3f(200.0F * u(rng), 200.0F * u(rng), 5.0F * u(rng));
  c.mean_W = c.origin_W + Eigen::Vector3f(30.0F * u(rng), 30.0F * u(rng), 10.0F * u(rng));
  const Eigen::Quaternionf q = Eigen::Quaternionf(u(rng), u(rng), u(rng), u(rng)).normalized();
  const Eigen::Vector3f sigma(std::exp(log_sigma(rng)), std::exp(log_sigma(rng)), std::exp(log_sigma(rng)));
  const Eigen::Matrix3f R = q.toRotationMatrix();
  const Eigen::Matrix3f cov = R * sigma.cwiseAbs2().asDiagonal() * R.transpose();
  c.covariance = 0.5F * (cov + cov.transpose());
  c.in_range = (counter % 3) != 0;
  return c;
}

TEST(ComponentQuantizer, HalfBitsRoundTrip) {
  for (const float v : {0.0F, 1.0F, -2.5F, 0.0099945068F, 65504.0F}) EXPECT_EQ(wire::decodeHalf(wire::encodeHalf(v)), v);
  EXPECT_EQ(wire::encodeHalf(1.0F), 0x3C00);
  EXPECT_TRUE(std::isinf(wire::decodeHalf(wire::encodeHalf(1e6F))));
}

// The invariant the DDS codec relies on: what the owner holds is exactly what a peer decodes.
TEST(ComponentQuantizer, RoundTripIsBitExactAfterSnapping) {
  constexpr int kComponents = 20000;
  std::mt19937_64 rng(42);
  int snapped_count = 0;
  for (int k = 1; k <= kComponents; ++k) {
    const GaussianComponent c = randomComponent(rng, static_cast<std::uint32_t>(k));
    const auto s = cq::snap(c);
    ASSERT_TRUE(s.has_value()) << k;
    ++snapped_count;
    const auto wire = cq::toWire(*s, s->origin_W);
    ASSERT_TRUE(wire.has_value());
    EXPECT_EQ(wire->counter, static_cast<std::uint32_t>(k));
    const auto back = cq::fromWire(*wire, s->origin_W, s->id);
    ASSERT_TRUE(back.has_value());
    ASSERT_TRUE(bitEqual(*back, *s)) << "component " << k;
    const auto again = cq::snap(*s);  // idempotent
    ASSERT_TRUE(again.has_value());
    ASSERT_TRUE(bitEqual(*again, *s)) << "component " << k;
    EXPECT_TRUE(GmmStore::isValid(*s));
  }
  EXPECT_EQ(snapped_count, kComponents);
}

// Surface components are much thinner across the surface than along it (measured in the
// default run: 4 of 5,430 snapped covariances re-encoded one ulp apart, so the team's digests
// never agreed). Whatever snap accepts must be a fixed point of the wire round trip.
TEST(ComponentQuantizer, ThinComponentsAreFixedPointsOfTheRoundTrip) {
  constexpr int kComponents = 100000;
  constexpr float kThinSigmaM = 0.0005F;  // 0.5 mm across, up to 2 m along: anisotropy 4000
  std::mt19937_64 rng(7);
  int accepted = 0;
  for (int k = 1; k <= kComponents; ++k) {
    const GaussianComponent c = randomComponent(rng, static_cast<std::uint32_t>(k), kThinSigmaM);
    const auto s = cq::snap(c);
    if (!s) continue;  // not representable: the caller drops and counts it
    ++accepted;
    const auto wire = cq::toWire(*s, s->origin_W);
    ASSERT_TRUE(wire.has_value()) << k;
    const auto back = cq::fromWire(*wire, s->origin_W, s->id);
    ASSERT_TRUE(back.has_value()) << k;
    ASSERT_TRUE(bitEqual(*back, *s)) << "component " << k;
  }
  EXPECT_GT(accepted, kComponents * 97 / 100);  // measured 98.6 %: the rest are not positive-definite in half precision or reach no fixed point
}

TEST(ComponentQuantizer, ErrorsStayWithinTheWirePrecision) {
  constexpr float kMeanTolM = 0.0005F + 2e-5F;  // 0.5 mm rounding plus float steps at 230 m
  // Half keeps 11 significant bits: each factor entry is off by <= 2^-11 of itself, so
  // Sigma = L L^T is off by about 2 * 2^-11 of its largest eigenvalue at most.
  constexpr double kCovRelTol = 2.5e-3;
  std::mt19937_64 rng(7);
  double worst_rel = 0.0;
  for (int k = 1; k <= 5000; ++k) {
    const GaussianComponent c = randomComponent(rng, static_cast<std::uint32_t>(k));
    const auto s = cq::snap(c);
    ASSERT_TRUE(s.has_value());
    EXPECT_LE((s->mean_W - c.mean_W).cwiseAbs().maxCoeff(), kMeanTolM);
    const Eigen::Matrix3d cd = c.covariance.cast<double>();
    const double lambda_max = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cd).eigenvalues().maxCoeff();
    const double rel = (s->covariance.cast<double>() - cd).norm() / lambda_max;
    worst_rel = std::max(worst_rel, rel);
    EXPECT_LE(rel, kCovRelTol);
    EXPECT_EQ(s->support, c.support);
    EXPECT_EQ(s->origin_W, c.origin_W);
    EXPECT_EQ(s->id, c.id);
    EXPECT_EQ(s->in_range, c.in_range);
  }
  RecordProperty("worst_relative_covariance_error", std::to_string(worst_rel));
}

TEST(ComponentQuantizer, RejectsUnrepresentableComponents) {
  std::mt19937_64 rng(3);
  const GaussianComponent good = randomComponent(rng, 1);
  ASSERT_TRUE(cq::snap(good).has_value());
  GaussianComponent far = good;
  far.mean_W = far.origin_W + Eigen::Vector3f(32.8F, 0.0F, 0.0F);
  EXPECT_FALSE(cq::snap(far).has_value());
  GaussianComponent edge = good;
  edge.mean_W = edge.origin_W + Eigen::Vector3f(0.0F, -32.7F, 0.0F);
  EXPECT_TRUE(cq::snap(edge).has_value());
  GaussianComponent nan_mean = good;
  nan_mean.mean_W.x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(cq::snap(nan_mean).has_value());
  GaussianComponent inf_cov = good;
  inf_cov.covariance(1, 1) = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(cq::snap(inf_cov).has_value());
  GaussianComponent singular = good;
  singular.covariance = Eigen::Vector3f(1.0F, 1.0F, 0.0F).asDiagonal();
  EXPECT_FALSE(cq::snap(singular).has_value());
  GaussianComponent indefinite = good;
  indefinite.covariance = Eigen::Vector3f(1.0F, -0.5F, 1.0F).asDiagonal();
  EXPECT_FALSE(cq::snap(indefinite).has_value());
  GaussianComponent underflow = good;  // std 1e-8 m: the half factor rounds to 0, singular
  underflow.covariance = Eigen::Vector3f(1.0F, 1.0F, 1e-16F).asDiagonal();
  EXPECT_FALSE(cq::snap(underflow).has_value());
  GaussianComponent huge = good;  // std 1e5 m overflows half
  huge.covariance = Eigen::Vector3f(1e10F, 1.0F, 1.0F).asDiagonal();
  EXPECT_FALSE(cq::snap(huge).has_value());
  GaussianComponent negative_support = good;
  negative_support.support = -1.0F;
  EXPECT_FALSE(cq::snap(negative_support).has_value());

  WireComponent w = *cq::toWire(good, good.origin_W);
  w.chol_f16[2] = 0;  // L11 = 0: singular
  EXPECT_FALSE(cq::fromWire(w, good.origin_W, good.id).has_value());
  w = *cq::toWire(good, good.origin_W);
  w.chol_f16[5] = 0x7E00;  // NaN
  EXPECT_FALSE(cq::fromWire(w, good.origin_W, good.id).has_value());
}

TEST(ComponentIdAllocator, CountsFromOneWithRobotAndIncarnation) {
  ComponentIdAllocator ids(12, 3);
  EXPECT_EQ(ids.issued(), 0U);
  for (std::uint32_t k = 1; k <= 1000; ++k) {
    const ComponentId id = ids.next();
    EXPECT_EQ(id.robot(), 12);
    EXPECT_EQ(id.incarnation(), 3);
    EXPECT_EQ(id.counter(), k);
  }
  EXPECT_EQ(ids.issued(), 1000U);
  EXPECT_EQ(ids.nextCounter(), 1001U);
}

}  // namespace
}  // namespace murmur::mapping
