// TeamMap: the one owner of a robot's store, ledger and digests. The store holds the team's
// total supports (the sum of each contributor's own), whatever order own frames and teammates'
// deltas arrive in; the digests kept incrementally equal a full scan.
#include <gtest/gtest.h>

#include <vector>

#include "robot_agent/sharing/team_map.h"
#include "tests/robot_agent/sharing/flat_component.h"

namespace murmur::sharing {
namespace {

using mapping::ComponentId;
using mapping::GaussianComponent;

constexpr int kTeam = 3;

constexpr auto* component = &testing::flatComponent;

TeamMap map(std::uint16_t robot) { return TeamMap({}, TeamMapMerger::Config{}, robot, kTeam, 1); }

float supportOf(const TeamMap& m, ComponentId id) { return m.store().find(id)->component.support; }

TEST(TeamMap, OwnFramesPutTheirComponentsAndIncrementsInTheStoreAndTheLedger) {
  TeamMap m = map(1);
  const std::vector<GaussianComponent> first{component(1, 1, 100.0F), component(1, 2, 50.0F)};
  const OwnApplied a = m.applyOwn(first, {});
  EXPECT_TRUE(a.own_supports.empty());  // new components carry their support themselves
  EXPECT_EQ(m.store().size(), 2U);
  const OwnApplied b = m.applyOwn({}, std::vector<mapping::SupportIncrement>{{first[0].id, 20.0F}});
  ASSERT_EQ(b.own_supports.size(), 1U);
  EXPECT_EQ(b.own_supports[0].id, first[0].id);
  EXPECT_FLOAT_EQ(b.own_supports[0].support, 120.0F);  // the absolute own contribution, what goes out
  EXPECT_FLOAT_EQ(supportOf(m, first[0].id), 120.0F);
  EXPECT_FLOAT_EQ(m.ledger().contribution(first[0].id, 1), 120.0F);
  EXPECT_EQ(m.digest(), m.scanDigest());
  EXPECT_EQ(m.shapes().at(1).count(), 2U);
}

TEST(TeamMap, ATeammatesRaiseAddsToTheTotalAndComesBackToRayTrace) {
  TeamMap m = map(1);
  const GaussianComponent own = component(1, 1, 100.0F);
  m.applyOwn(std::vector<GaussianComponent>{own}, {});
  TeamDelta d{2, 1, 1, 0, {component(2, 1, 30.0F)}, {{own.id, 40.0F}}, 0, 0, 0};
  const RemoteApplied r = m.applyRemote(d);
  ASSERT_EQ(r.inserted.size(), 1U);
  EXPECT_EQ(r.inserted[0].id, ComponentId::make(2, 1, 1));
  EXPECT_EQ(r.own_inserted, 0U);
  ASSERT_EQ(r.raises.size(), 1U);
  EXPECT_EQ(r.raises[0].component.id, own.id);
  EXPECT_FLOAT_EQ(r.raises[0].from, 100.0F);
  EXPECT_FLOAT_EQ(r.raises[0].component.support, 140.0F);  // own 100 + teammate 40
  EXPECT_FLOAT_EQ(supportOf(m, own.id), 140.0F);
  // The robot's own further evidence adds to its own share, not to the teammate's.
  const OwnApplied more = m.applyOwn({}, std::vector<mapping::SupportIncrement>{{own.id, 10.0F}});
  ASSERT_EQ(more.own_supports.size(), 1U);
  EXPECT_FLOAT_EQ(more.own_supports[0].support, 110.0F);
  EXPECT_FLOAT_EQ(supportOf(m, own.id), 150.0F);
  // A re-delivery changes nothing and traces nothing.
  const RemoteApplied again = m.applyRemote(d);
  EXPECT_TRUE(again.inserted.empty());
  EXPECT_TRUE(again.raises.empty());
  EXPECT_FLOAT_EQ(supportOf(m, own.id), 150.0F);
  EXPECT_EQ(m.digest(), m.scanDigest());
}

// Robot 1's own frames and robot 2's delta, applied in either order: the same store, ledger
// and digest (the team total is the sum of the contributors' own).
TEST(TeamMap, OwnAndRemoteInEitherOrderGiveTheSameMap) {
  const GaussianComponent own = component(1, 1, 100.0F);
  const std::vector<mapping::SupportIncrement> raise{{own.id, 25.0F}};
  const TeamDelta from2{2, 1, 1, 0, {component(2, 1, 30.0F)}, {{own.id, 40.0F}}, 0, 0, 0};
  TeamMap a = map(1), b = map(1);
  a.applyOwn(std::vector<GaussianComponent>{own}, {});
  a.applyOwn({}, raise);
  a.applyRemote(from2);
  b.applyOwn(std::vector<GaussianComponent>{own}, {});
  b.applyRemote(from2);
  b.applyOwn({}, raise);
  EXPECT_EQ(a.digest(), b.digest());
  EXPECT_FLOAT_EQ(supportOf(a, own.id), 165.0F);
  EXPECT_FLOAT_EQ(supportOf(b, own.id), 165.0F);
  EXPECT_FLOAT_EQ(a.ledger().contribution(own.id, 1), 125.0F);
  EXPECT_FLOAT_EQ(b.ledger().contribution(own.id, 1), 125.0F);
  EXPECT_EQ(a.digest(), a.scanDigest());
}

// A checkpoint restores the store and the ledger bit for bit and hands back what to ray trace.
TEST(TeamMap, ACheckpointRestoresStoreAndLedger) {
  TeamMap m = map(1);
  const GaussianComponent own = component(1, 1, 100.0F);
  m.applyOwn(std::vector<GaussianComponent>{own}, {});
  m.applyRemote({2, 1, 1, 0, {component(2, 1, 30.0F)}, {{own.id, 40.0F}}, 0, 0, 0});
  Checkpoint cp;
  cp.robot = 1;
  cp.incarnation = 1;
  m.exportTo(cp);
  TeamMap restored({}, TeamMapMerger::Config{}, 1, kTeam, 2);
  const std::vector<GaussianComponent> inserted = restored.restore(cp);
  EXPECT_EQ(inserted.size(), 2U);
  EXPECT_EQ(restored.digest(), m.digest());
  EXPECT_FLOAT_EQ(restored.ledger().contribution(own.id, 2), 40.0F);
  EXPECT_EQ(restored.componentsOf(1).size(), 1U);
  EXPECT_FLOAT_EQ(restored.componentsOf(1).front().support, 100.0F);  // its own share
}

}  // namespace
}  // namespace murmur::sharing
