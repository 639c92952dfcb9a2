#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "robot_agent/sharing/store_digest.h"
#include "robot_agent/sharing/team_map_merger.h"
#include "tests/robot_agent/sharing/flat_component.h"

namespace murmur::sharing {
namespace {

using mapping::ComponentId;
using mapping::GaussianComponent;

constexpr int kTeam = 3;

constexpr auto* component = &testing::flatComponent;

/// A robot's view of the team map: the store, reduced to id -> component, plus the merger.
struct Replica {
  explicit Replica(std::uint16_t self) : merger(TeamMapMerger::Config{}, self, kTeam) {}
  void apply(const TeamDelta& d) {
    const MergeResult r = merger.merge(d, [&](ComponentId id) { return store.count(id) > 0; });
    for (const GaussianComponent& c : r.new_components) store[c.id] = c;
    for (const SupportChange& s : r.support_totals) store.at(s.id).support = s.support;
  }
  StoreDigest digest() const {
    StoreDigest d;
    for (const auto& [id, c] : store) d.add(c);
    return d;
  }
  TeamMapMerger merger;
  std::map<ComponentId, GaussianComponent> store;
};

/// Deltas of a little history: robots 1 and 2 create components, then raise supports of
/// their own and of each other's components.
std::vector<TeamDelta> history() {
  std::vector<TeamDelta> deltas;
  std::uint32_t seq = 0;
  for (std::uint16_t robot : {1, 2}) {
    TeamDelta d{robot, 1, ++seq, 0, {}, {}, 0, 0, 0};
    for (std::uint32_t i = 1; i <= 20; ++i) d.added.push_back(component(robot, i, 160.0F + static_cast<float>(i)));
    deltas.push_back(d);
  }
  // Growing absolute contributions (each later one supersedes the earlier).
  for (int round = 1; round <= 3; ++round) {
    for (std::uint16_t robot : {1, 2}) {
      TeamDelta d{robot, 1, ++seq, 0, {}, {}, 0, 0, 0};
      for (std::uint32_t i = 1; i <= 20; i += 3) {
        d.supports.push_back({ComponentId::make(1, 1, i), 161.0F + 10.0F * static_cast<float>(round) + 0.1F * static_cast<float>(robot)});
        d.supports.push_back({ComponentId::make(2, 1, i), 170.0F + 7.5F * static_cast<float>(round)});
      }
      deltas.push_back(d);
    }
  }
  return deltas;
}

TEST(TeamMapMerger, AnyPermutationAndDuplicationGivesTheSameDigest) {
  const std::vector<TeamDelta> deltas = history();
  Replica reference(3);
  for (const TeamDelta& d : deltas) reference.apply(d);
  const StoreDigest expected = reference.digest();
  EXPECT_EQ(expected.count(), 40U);
  std::mt19937 rng(42);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<TeamDelta> shuffled = deltas;
    for (int dup = 0; dup < 5; ++dup) shuffled.push_back(deltas[rng() % deltas.size()]);
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    Replica replica(3);
    for (const TeamDelta& d : shuffled) replica.apply(d);
    ASSERT_EQ(replica.digest().value(), expected.value()) << "trial " << trial;
    ASSERT_EQ(replica.merger.heldUpdates(), 0U) << "every held update found its component";
  }
}

TEST(TeamMapMerger, SupportsSumOneAbsoluteValuePerContributor) {
  Replica r(3);
  r.apply({1, 1, 1, 0, {component(1, 1, 100.0F)}, {}});
  r.apply({2, 1, 1, 0, {}, {{ComponentId::make(1, 1, 1), 30.0F}}});
  r.apply({2, 1, 2, 0, {}, {{ComponentId::make(1, 1, 1), 20.0F}}});  // older value, reordered: ignored
  r.apply({1, 1, 2, 0, {}, {{ComponentId::make(1, 1, 1), 140.0F}}});
  EXPECT_FLOAT_EQ(r.store.at(ComponentId::make(1, 1, 1)).support, 170.0F);
}

TEST(TeamMapMerger, UpdateBeforeItsComponentIsHeldThenApplied) {
  Replica r(3);
  r.apply({2, 1, 1, 0, {}, {{ComponentId::make(1, 1, 7), 50.0F}}});
  EXPECT_EQ(r.store.size(), 0U);
  EXPECT_EQ(r.merger.heldUpdates(), 1U);
  r.apply({1, 1, 1, 0, {component(1, 7, 100.0F)}, {}});
  EXPECT_EQ(r.merger.heldUpdates(), 0U);
  EXPECT_FLOAT_EQ(r.store.at(ComponentId::make(1, 1, 7)).support, 150.0F);
}

TEST(TeamMapMerger, HeldUpdatesAreBounded) {
  TeamMapMerger::Config config;
  config.max_held_updates = 10;
  TeamMapMerger merger(config, 3, kTeam);
  TeamDelta d{2, 1, 1, 0, {}, {}, 0, 0, 0};
  for (std::uint32_t i = 1; i <= 25; ++i) d.supports.push_back({ComponentId::make(1, 1, i), 5.0F});
  merger.merge(d, [](ComponentId) { return false; });
  EXPECT_EQ(merger.heldUpdates(), 10U);
  EXPECT_EQ(merger.droppedHeld(), 15U);
}

TEST(TeamMapMerger, BadMessagesAreRejectedCountedAndChangeNothing) {
  Replica r(3);
  r.apply({1, 1, 1, 0, {component(1, 1, 100.0F)}, {}});
  const StoreDigest before = r.digest();
  auto merge = [&](const TeamDelta& d) {
    const MergeResult result = r.merger.merge(d, [&](ComponentId id) { return r.store.count(id) > 0; });
    for (const GaussianComponent& c : result.new_components) r.store[c.id] = c;
    for (const SupportChange& s : result.support_totals) r.store.at(s.id).support = s.support;
    return result;
  };
  GaussianComponent nan = component(1, 2, 10.0F);
  nan.mean_W.x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(merge({1, 1, 2, 0, {nan}, {}}).rejected[static_cast<int>(RejectReason::kNonFinite)], 1U);
  GaussianComponent not_pd = component(1, 3, 10.0F);
  not_pd.covariance(2, 2) = -0.01F;
  EXPECT_EQ(merge({1, 1, 3, 0, {not_pd}, {}}).rejected[static_cast<int>(RejectReason::kNotPositiveDefinite)], 1U);
  GaussianComponent asym = component(1, 4, 10.0F);
  asym.covariance(0, 1) = 0.01F;
  EXPECT_EQ(merge({1, 1, 4, 0, {asym}, {}}).rejected[static_cast<int>(RejectReason::kNotPositiveDefinite)], 1U);
  EXPECT_EQ(merge({1, 1, 5, 0, {component(2, 9, 10.0F)}, {}}).rejected[static_cast<int>(RejectReason::kForeignId)], 1U)
      << "robot 1 may not create robot 2's components";
  EXPECT_EQ(merge({1, 1, 6, 0, {component(1, 6, -5.0F)}, {}}).rejected[static_cast<int>(RejectReason::kBadSupport)], 1U);
  EXPECT_EQ(merge({1, 1, 7, 0, {}, {{ComponentId::make(1, 1, 1), std::numeric_limits<float>::infinity()}}})
                .rejected[static_cast<int>(RejectReason::kBadSupport)],
            1U);
  const MergeResult stranger = merge({9, 1, 1, 0, {component(9, 1, 10.0F)}, {}});
  EXPECT_TRUE(stranger.rejected_whole);
  EXPECT_EQ(stranger.rejected[static_cast<int>(RejectReason::kUnknownSender)], 1U);
  TeamDelta huge{1, 1, 8, 0, {}, {}, 0, 0, 0};
  huge.added.assign(9000, component(1, 100, 1.0F));
  EXPECT_TRUE(merge(huge).rejected_whole);
  EXPECT_EQ(r.digest().value(), before.value()) << "no bad value reached the store";
  EXPECT_EQ(r.digest().count(), before.count());
}

TEST(StoreDigest, IsOrderIndependentAndInvertible) {
  StoreDigest a, b;
  const GaussianComponent c1 = component(1, 1, 10.0F), c2 = component(2, 5, 20.0F);
  a.add(c1);
  a.add(c2);
  b.add(c2);
  b.add(c1);
  EXPECT_EQ(a.value(), b.value());
  GaussianComponent c3 = c2;
  c3.support = 20.5F;
  b.remove(c2);
  b.add(c3);
  EXPECT_NE(a.value(), b.value());
  b.remove(c3);
  b.add(c2);
  EXPECT_EQ(a.value(), b.value());
}

}  // namespace
}  // namespace murmur::sharing
