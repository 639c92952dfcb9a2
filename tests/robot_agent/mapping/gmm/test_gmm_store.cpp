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

// Each query walks the index unless its range spans more cells than the index holds
// (scan_cell_cost 0), tests every entry (a huge cost), or chooses (the default): all three give
// the oracle's answer.
class GmmStoreQueries : public ::testing::TestWithParam<float> {};

TEST_P(GmmStoreQueries, BoxQueriesMatchBruteForce) {
  GmmStore::Config config;
  config.index_cell_m = 0.7F;
  config.max_cells_per_component = 8;  // exercise the oversized list too
  config.scan_cell_cost = GetParam();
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
INSTANTIATE_TEST_SUITE_P(WalkScanOrChoose, GmmStoreQueries, ::testing::Values(0.0F, 1.0e9F, GmmStore::Config{}.scan_cell_cost));

// Sensor origins 10-14 m from their means (a long-range camera): a slab's beam query then
// searches far more cells than the store holds entries, and the store tests its contiguous
// array of boxes instead (forced here too). That array is kept by insert, update and erase
// (which moves the last entry into the gap), so it is checked after many of each, and against
// all().
TEST(GmmStore, WholeStoreScansMatchBruteForceAfterInsertsUpdatesAndErases) {
  GmmStore::Config config;
  config.scan_cell_cost = 1.0e9F;
  GmmStore store(config);
  std::vector<GaussianComponent> cs = test::randomComponents(2000, 6.0F, 11, 0.2F);
  for (auto& c : cs) c.origin_W = c.mean_W + Eigen::Vector3f(10.0F, -4.0F, 6.0F) * (1.0F + 0.1F * (c.support / 410.0F));
  std::set<std::uint64_t> live;
  std::mt19937 rng(17);
  std::uniform_int_distribution<std::size_t> pick(0, cs.size() - 1);
  for (std::size_t i = 0; i < cs.size(); ++i) {
    ASSERT_EQ(store.insert(cs[i]), GmmStore::Status::kOk);
    live.insert(cs[i].id.value);
    if (i % 3 == 2) {  // interleaved erases (any live one) and updates
      const std::size_t k = pick(rng) % (i + 1);
      if (store.erase(cs[k].id)) live.erase(cs[k].id.value);
      const std::size_t m = pick(rng) % (i + 1);
      if (live.count(cs[m].id.value) != 0) {
        cs[m].mean_W += Eigen::Vector3f(0.5F, 0.0F, -0.25F);
        ASSERT_EQ(store.update(cs[m]), GmmStore::Status::kOk);
      }
    }
  }
  ASSERT_EQ(store.size(), live.size());
  std::vector<std::uint64_t> all_ids = ids(store.all());
  EXPECT_EQ(all_ids, std::vector<std::uint64_t>(live.begin(), live.end()));
  std::uniform_real_distribution<float> u(-7.0F, 7.0F);
  std::vector<const GmmStore::Entry*> out;
  std::size_t met = 0;
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3f c(u(rng), u(rng), u(rng));
    const Eigen::Vector3f h(0.05F, 4.0F, 1.6F);  // a slab of a local grid
    const Aabb box{c - h, c + h};
    store.queryBeamBox(box, out);
    const std::vector<std::uint64_t> expected = bruteForce(cs, live, box, true, store.config().sigma_extent);
    ASSERT_EQ(ids(out), expected) << q;
    met += expected.size();
  }
  EXPECT_GT(met, 200U);  // the queries do meet components
  for (const auto& c : cs) store.erase(c.id);
  EXPECT_EQ(store.size(), 0U);
  EXPECT_TRUE(store.all().empty());
  store.queryBeamBox(Aabb{Eigen::Vector3f::Constant(-1e4F), Eigen::Vector3f::Constant(1e4F)}, out);
  EXPECT_TRUE(out.empty());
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
