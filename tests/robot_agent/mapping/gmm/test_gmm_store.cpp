#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "robot_agent/mapping/gmm/gmm_store.h"
#include "tests/robot_agent/mapping/gmm/random_components.h"

namespace murmur::mapping {
namespace {

std::vector<std::uint64_t> ids(const std::vector<const GmmStore::Entry*>& v) {
  std::vector<std::uint64_t> out;
  for (const auto* e : v) out.push_back(e->component.id.value);
  return out;
}

// Oracle: every component's exact k-sigma box tested against the query.
std::vector<std::uint64_t> bruteForce(const std::vector<GaussianComponent>& cs, const std::set<std::uint64_t>& live,
                                      const Aabb& q, bool beam, float k) {
  std::vector<std::uint64_t> out;
  for (const auto& c : cs) {
    if (live.count(c.id.value) == 0) continue;
    Aabb b = GmmStore::ellipsoidBox(c, k);
    if (beam) b = b.merged(Aabb{c.origin_W, c.origin_W});
    if (b.intersects(q)) out.push_back(c.id.value);
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(GmmStore, BoxQueriesMatchBruteForce) {
  GmmStore::Config config;
  config.index_cell_m = 0.7F;
  config.max_cells_per_component = 8;  // exercise the oversized list too
  GmmStore store(config);
  std::vector<GaussianComponent> cs = test::randomComponents(1500, 10.0F, 3);
  std::set<std::uint64_t> live;
  for (const auto& c : cs) {
    ASSERT_EQ(store.insert(c), GmmStore::Status::kOk);
    live.insert(c.id.value);
  }
  // Erase some, move some (update with a new mean).
  for (std::size_t i = 0; i < cs.size(); i += 7) {
    ASSERT_TRUE(store.erase(cs[i].id));
    live.erase(cs[i].id.value);
  }
  for (std::size_t i = 3; i < cs.size(); i += 11) {
    if (live.count(cs[i].id.value) == 0) continue;
    cs[i].mean_W += Eigen::Vector3f(3.0F, -2.0F, 1.0F);
    ASSERT_EQ(store.update(cs[i]), GmmStore::Status::kOk);
  }
  ASSERT_EQ(store.size(), live.size());
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-12.0F, 12.0F);
  std::uniform_real_distribution<float> half(0.0F, 3.0F);
  std::vector<const GmmStore::Entry*> out;
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector3f c(u(rng), u(rng), u(rng));
    const Eigen::Vector3f h(half(rng), half(rng), q % 10 == 0 ? 0.0F : half(rng));
    const Aabb box{c - h, c + h};
    store.queryBox(box, out);
    ASSERT_EQ(ids(out), bruteForce(cs, live, box, false, config.sigma_extent)) << q;
    store.queryBeamBox(box, out);
    ASSERT_EQ(ids(out), bruteForce(cs, live, box, true, config.sigma_extent)) << q;
  }
  store.queryBox(Aabb{Eigen::Vector3f::Constant(-1e4F), Eigen::Vector3f::Constant(1e4F)}, out);
  EXPECT_EQ(out.size(), live.size());
  EXPECT_GT(store.memoryBytes(), live.size() * sizeof(GaussianComponent));
}

TEST(GmmStore, InsertUpdateEraseAndSupport) {
  GmmStore store;
  GaussianComponent c = test::randomComponents(1, 1.0F, 9).front();
  EXPECT_EQ(store.insert(c), GmmStore::Status::kOk);
  EXPECT_EQ(store.insert(c), GmmStore::Status::kDuplicateId);
  EXPECT_TRUE(store.addSupport(c.id, 2.5F));
  EXPECT_FLOAT_EQ(store.find(c.id)->component.support, c.support + 2.5F);
  EXPECT_TRUE(store.setSupport(c.id, 4.0F));
  EXPECT_FALSE(store.setSupport(c.id, -1.0F));
  EXPECT_TRUE(store.find(c.id)->information.isApprox(c.covariance.inverse(), 1e-3F));
  GaussianComponent other = c;
  other.id = ComponentId::make(9, 9, 9);
  EXPECT_EQ(store.update(other), GmmStore::Status::kUnknownId);
  other.covariance = -Eigen::Matrix3f::Identity();
  EXPECT_EQ(store.insert(other), GmmStore::Status::kInvalidComponent);
  other.covariance = Eigen::Matrix3f::Identity();
  other.mean_W.x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(store.insert(other), GmmStore::Status::kInvalidComponent);
  EXPECT_TRUE(store.erase(c.id));
  EXPECT_FALSE(store.erase(c.id));
  EXPECT_EQ(store.find(c.id), nullptr);
  EXPECT_EQ(store.size(), 0U);
}

}  // namespace
}  // namespace murmur::mapping
