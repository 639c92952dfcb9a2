#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "robot_agent/mapping/update/component_updater.h"

namespace murmur::mapping {
namespace {

GaussianComponent patch(std::uint32_t counter, const Eigen::Vector3f& mean, bool in_range) {
  GaussianComponent c;
  c.id = ComponentId::make(1, 1, counter);
  c.support = 160.0F;
  c.origin_W = Eigen::Vector3f(0.0F, 0.0F, 1.5F);
  c.mean_W = mean;
  c.covariance = Eigen::Vector3f(0.02F * 0.02F, 0.3F * 0.3F, 0.25F * 0.25F).asDiagonal();  // a wall patch
  c.in_range = in_range;
  return c;
}

// Samples of `c` truncated to Mahalanobis^2 < max_d (inside the gate).
std::vector<Eigen::Vector3f> samplesOf(const GaussianComponent& c, int n, float max_d, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g;
  const Eigen::Matrix3f L = c.covariance.llt().matrixL();
  std::vector<Eigen::Vector3f> out;
  while (static_cast<int>(out.size()) < n) {
    const Eigen::Vector3f z(g(rng), g(rng), g(rng));
    if (z.squaredNorm() < max_d) out.push_back(c.mean_W + L * z);
  }
  return out;
}

/// What the store's owner does with a match: adds each increment to its component.
void applyTo(GmmStore& store, const ComponentUpdater::Result& r) {
  for (const SupportIncrement& s : r.raised) store.addSupport(s.id, s.delta);
}

TEST(ComponentUpdater, PointsFromAComponentRaiseItsSupportOnly) {
  GmmStore store;
  const GaussianComponent wall = patch(1, Eigen::Vector3f(3.0F, 0.0F, 1.5F), true);
  const GaussianComponent far = patch(2, Eigen::Vector3f(3.0F, 4.0F, 1.5F), true);
  ASSERT_EQ(store.insert(wall), GmmStore::Status::kOk);
  ASSERT_EQ(store.insert(far), GmmStore::Status::kOk);
  const auto points = samplesOf(wall, 300, 6.0F, 3);
  const std::vector<std::uint8_t> in_range(points.size(), 1);
  std::vector<std::uint32_t> novel(points.size());
  for (std::uint32_t i = 0; i < novel.size(); ++i) novel[i] = i;
  const std::vector<std::uint8_t> free_space(points.size(), 0);
  const ComponentUpdater updater;
  const auto r = updater.match(BeamBatch{wall.origin_W, points, in_range}, novel, free_space, store);
  EXPECT_FLOAT_EQ(store.find(wall.id)->component.support, wall.support);  // matching leaves the store as it is
  applyTo(store, r);
  EXPECT_TRUE(r.unmatched.empty());  // nothing left for EM: no new component
  EXPECT_EQ(r.matched_points, points.size());
  ASSERT_EQ(r.raised.size(), 1U);
  EXPECT_EQ(r.raised[0].id, wall.id);
  EXPECT_NEAR(store.find(wall.id)->component.support, wall.support + 300.0F, 1e-2F);
  EXPECT_FLOAT_EQ(store.find(far.id)->component.support, far.support);
  EXPECT_EQ(store.size(), 2U);
}

TEST(ComponentUpdater, FractionalSplitFollowsInverseDistances) {
  GmmStore store;
  GaussianComponent a = patch(1, Eigen::Vector3f(3.0F, 0.0F, 1.5F), true);
  GaussianComponent b = patch(2, Eigen::Vector3f(3.0F, 0.3F, 1.5F), true);
  store.insert(a);
  store.insert(b);
  const std::vector<Eigen::Vector3f> z{Eigen::Vector3f(3.0F, 0.1F, 1.5F)};
  const std::vector<std::uint8_t> in_range{1};
  const std::vector<std::uint32_t> novel{0};
  const std::vector<std::uint8_t> free_space{0};
  const auto r = ComponentUpdater().match(BeamBatch{a.origin_W, z, in_range}, novel, free_space, store);
  applyTo(store, r);
  const float da = (0.1F * 0.1F) / (0.3F * 0.3F);
  const float db = (0.2F * 0.2F) / (0.3F * 0.3F);
  const float wa = (1.0F / da) / (1.0F / da + 1.0F / db);
  EXPECT_EQ(r.raised.size(), 2U);
  EXPECT_NEAR(store.find(a.id)->component.support - a.support, wa, 1e-4F);
  EXPECT_NEAR(store.find(b.id)->component.support - b.support, 1.0F - wa, 1e-4F);
}

TEST(ComponentUpdater, FreeSpaceBeamsNeedANearbySensorOrigin) {
  GmmStore store;
  const GaussianComponent nr = patch(1, Eigen::Vector3f(5.0F, 0.0F, 1.5F), false);  // no-return component
  store.insert(nr);
  const auto points = samplesOf(nr, 50, 6.0F, 4);
  const std::vector<std::uint8_t> in_range(points.size(), 0);
  std::vector<std::uint32_t> novel(points.size());
  for (std::uint32_t i = 0; i < novel.size(); ++i) novel[i] = i;
  const std::vector<std::uint8_t> free_space(points.size(), 1);
  const ComponentUpdater updater;  // d_s = 0.5 m
  const auto far = updater.match(BeamBatch{nr.origin_W + Eigen::Vector3f(0.0F, 0.8F, 0.0F), points, in_range}, novel,
                                 free_space, store);
  applyTo(store, far);
  EXPECT_EQ(far.unmatched.size(), points.size());
  EXPECT_FLOAT_EQ(store.find(nr.id)->component.support, nr.support);
  const auto near = updater.match(BeamBatch{nr.origin_W + Eigen::Vector3f(0.0F, 0.2F, 0.0F), points, in_range}, novel,
                                  free_space, store);
  applyTo(store, near);
  EXPECT_TRUE(near.unmatched.empty());
  EXPECT_NEAR(store.find(nr.id)->component.support, nr.support + 50.0F, 1e-3F);
  // In-range points never match a no-return component.
  const std::vector<std::uint8_t> hits(points.size(), 1);
  const auto kinds = updater.match(BeamBatch{nr.origin_W, points, hits}, novel, free_space, store);
  EXPECT_EQ(kinds.unmatched.size(), points.size());
}

}  // namespace
}  // namespace murmur::mapping
