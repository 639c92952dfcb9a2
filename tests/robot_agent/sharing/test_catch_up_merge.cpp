#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "robot_agent/sharing/map_outbox.h"
#include "robot_agent/sharing/team_map_merger.h"

namespace murmur::sharing {
namespace {

using mapping::ComponentId;
using mapping::GaussianComponent;

constexpr int kTeam = 3;

GaussianComponent component(std::uint16_t robot, std::uint16_t incarnation, std::uint32_t counter, float support) {
  GaussianComponent c;
  c.id = ComponentId::make(robot, incarnation, counter);
  c.support = support;
  c.mean_W = Eigen::Vector3f(static_cast<float>(counter), static_cast<float>(robot), 1.0F);
  c.origin_W = Eigen::Vector3f(static_cast<float>(counter / 10), 0.0F, 1.0F);  // ten per frame
  c.covariance = Eigen::Vector3f(0.04F, 0.02F, 0.001F).asDiagonal();
  return c;
}

auto nothingKnown = [](ComponentId) { return false; };

int rejectedTotal(const MergeResult& r) {
  int n = 0;
  for (auto v : r.rejected) n += static_cast<int>(v);
  return n;
}

TEST(CatchUpMerge, ARestartedRobotAcceptsItsOwnOlderDataBack) {
  TeamMapMerger robot2(TeamMapMerger::Config{}, 2, kTeam, /*self_incarnation=*/2);
  TeamDelta back{1, 1, 5, 0, {component(2, 1, 7, 40.0F)}, {}, 2, 1, 0};
  const MergeResult r = robot2.merge(back, nothingKnown);
  EXPECT_EQ(rejectedTotal(r), 0) << r.first_reason;
  ASSERT_EQ(r.new_components.size(), 1U);
  EXPECT_EQ(robot2.ownContribution(back.added[0].id), 40.0F);
  // Its own contributions (to anyone's component) come back as the max of both.
  robot2.restoreContribution(ComponentId::make(3, 1, 1), 2, 5.0F);
  TeamDelta contributions{1, 1, 6, 0, {}, {{ComponentId::make(3, 1, 1), 9.0F}}, 0, 0, 2};
  (void)robot2.merge(contributions, [](ComponentId) { return true; });
  EXPECT_EQ(robot2.ownContribution(ComponentId::make(3, 1, 1)), 9.0F);
  EXPECT_EQ(robot2.ledger().contribution(ComponentId::make(3, 1, 1), 1), 0.0F) << "not credited to the sender";
}

TEST(CatchUpMerge, ReturnsToOthersAreSkippedAndForgedOnesRejected) {
  TeamMapMerger robot2(TeamMapMerger::Config{}, 2, kTeam, 2);
  // Robot 1 returning robot 3's data to robot 3: not for robot 2, skipped, nothing counted.
  TeamDelta relay{1, 1, 1, 0, {component(3, 1, 1, 10.0F)}, {{ComponentId::make(1, 1, 1), 10.0F}}, 3, 1, 3};
  MergeResult r = robot2.merge(relay, [](ComponentId) { return true; });
  EXPECT_EQ(rejectedTotal(r), 0);
  EXPECT_EQ(r.not_addressed, 2U);
  EXPECT_TRUE(r.new_components.empty());
  EXPECT_EQ(robot2.ledger().contribution(ComponentId::make(1, 1, 1), 3), 0.0F);
  // Robot 2's *current* incarnation is its own to create, never to be handed.
  TeamDelta current{1, 1, 3, 0, {component(2, 2, 1, 10.0F)}, {}, 2, 2, 0};
  r = robot2.merge(current, nothingKnown);
  EXPECT_EQ(r.rejected[static_cast<int>(RejectReason::kForeignId)], 1U);
  EXPECT_TRUE(r.new_components.empty());
  // A first incarnation has nothing to get back.
  TeamMapMerger fresh(TeamMapMerger::Config{}, 2, kTeam, 1);
  TeamDelta back{1, 1, 4, 0, {component(2, 1, 1, 10.0F)}, {{ComponentId::make(1, 1, 1), 10.0F}}, 2, 1, 2};
  r = fresh.merge(back, [](ComponentId) { return true; });
  EXPECT_EQ(r.rejected[static_cast<int>(RejectReason::kForeignId)], 2U);
  EXPECT_EQ(fresh.ledger().contribution(ComponentId::make(1, 1, 1), 2), 0.0F);
}

TEST(CatchUpMerge, ASenderMayResendItsOlderIncarnations) {
  TeamMapMerger robot1(TeamMapMerger::Config{}, 1, kTeam, 1);
  TeamDelta old{2, 3, 1, 0, {component(2, 1, 4, 10.0F), component(2, 1, 5, 11.0F)}, {}, 2, 1, 0};
  const MergeResult r = robot1.merge(old, nothingKnown);
  EXPECT_EQ(rejectedTotal(r), 0) << r.first_reason;
  EXPECT_EQ(r.new_components.size(), 2U);
  // But an older incarnation's ids under the current header are foreign.
  TeamDelta mislabeled{2, 3, 2, 0, {component(2, 1, 6, 10.0F)}, {}, 0, 0, 0};
  EXPECT_EQ(robot1.merge(mislabeled, nothingKnown).rejected[static_cast<int>(RejectReason::kForeignId)], 1U);
}

TEST(CatchUpMerge, BulkChunksAreBoundedAndGroupedByOwner) {
  MapOutbox::Config config;
  config.bulk_chunk_bytes = 1000;
  MapOutbox outbox(config, 0.0);
  std::vector<GaussianComponent> comps;
  for (std::uint32_t i = 1; i <= 100; ++i) comps.push_back(component(1, i <= 40 ? 1 : 2, i, 5.0F));
  std::vector<SupportChange> contributions;
  for (std::uint32_t i = 1; i <= 300; ++i) contributions.push_back({ComponentId::make(static_cast<std::uint16_t>(1 + i % 3), 1, i), 2.0F});
  outbox.addBulk(0, comps, contributions, 0);
  const std::size_t chunks = outbox.pendingBulk();
  outbox.addBulk(0, comps, contributions, 0);  // the same tag replaces, never piles up
  EXPECT_EQ(outbox.pendingBulk(), chunks);
  std::set<std::uint64_t> seen;
  std::size_t supports = 0;
  while (std::optional<TeamDelta> d = outbox.next(0.0)) {
    std::set<std::uint32_t> owners;
    for (const GaussianComponent& c : d->added) {
      owners.insert(static_cast<std::uint32_t>(c.id.value >> 32));
      EXPECT_EQ(c.id.incarnation(), d->owner_incarnation);
      seen.insert(c.id.value);
    }
    EXPECT_LE(owners.size(), 1U);
    EXPECT_LE(config.overhead_bytes_per_delta + 40 * d->added.size() + 16 * d->supports.size(), 2000U);
    supports += d->supports.size();
  }
  EXPECT_EQ(seen.size(), 100U);
  EXPECT_EQ(supports, 300U);
  EXPECT_TRUE(outbox.empty());
}

TEST(CatchUpMerge, FreshDataAndBulkTakeTurnsUnderTheCap) {
  MapOutbox::Config config;
  config.bulk_chunk_bytes = 2000;
  MapOutbox outbox(config, 10000.0);  // 8 kB/s for the map
  std::vector<GaussianComponent> old;
  for (std::uint32_t i = 1; i <= 500; ++i) old.push_back(component(1, 1, i, 5.0F));
  outbox.addBulk(0, old, {}, 0);
  std::uint32_t counter = 1000;
  std::size_t fresh_sent = 0, bulk_sent = 0;
  double bytes = 0.0;
  for (int step = 0; step < 200; ++step) {  // 20 s at 10 Hz, 5 fresh components per step
    const double now = 0.1 * step;
    std::vector<GaussianComponent> fresh;
    for (int k = 0; k < 5; ++k) fresh.push_back(component(1, 2, ++counter, 1.0F));
    outbox.addComponents(fresh);
    while (std::optional<TeamDelta> d = outbox.next(now)) {
      (d->owner == 0 ? fresh_sent : bulk_sent) += d->added.size();
      bytes += config.overhead_bytes_per_delta + 40.0 * static_cast<double>(d->added.size());
    }
  }
  EXPECT_EQ(bulk_sent, 500U) << "the catch-up completes while fresh data flows";
  EXPECT_GE(fresh_sent, 900U) << "fresh data is not starved";
  EXPECT_LE(bytes, 8000.0 * 20.0 + config.max_delta_bytes) << "within the budget";
}

}  // namespace
}  // namespace murmur::sharing
