#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <set>

#include "robot_agent/app/mapping_node.h"
#include "robot_agent/sharing/store_checkpoint.h"
#include "tests/robot_agent/mapping/frame/synthetic_depth_scene.h"

namespace murmur::robot_agent {
namespace {

constexpr int kTeam = 3;
constexpr double kTickS = 0.1;

/// Three MappingNodes exchanging deltas and telemetry reports in memory (a lossless,
/// unlimited link; the processes over DDS are in tests/integration).
class Team {
 public:
  void start(std::uint16_t robot, std::uint16_t incarnation) {
    mapping::FrameMapper::Config config;
    nodes_[robot] = std::make_unique<MappingNode>(config, sharing::TeamMapMerger::Config{}, sharing::MapOutbox::Config{},
                                                  sharing::TeamSync::Config{}, 0.0, robot, incarnation, kTeam,
                                                  mapping::FrameMapper::TimeSource{});
  }
  void crash(std::uint16_t robot) { nodes_.erase(robot); }
  MappingNode& node(std::uint16_t robot) { return *nodes_.at(robot); }

  /// One frame of `robot` looking along `yaw_rad` from `position_W`.
  void frame(std::uint16_t robot, const Eigen::Vector3d& position_W, double yaw_rad) {
    const Eigen::Isometry3d T_W_C = mapping::testing::cameraLookingAlong(position_W, yaw_rad);
    const mapping::testing::TestFrame f =
        mapping::testing::renderSyntheticFrame(scene_, 64, 48, 90.0, 8.0F, T_W_C, 0.005, 11 + robot);
    node(robot).onFrame(f.view(), position_W, static_cast<std::uint64_t>(now_s_ * 1e9));
    step();
  }
  /// Advances one tick: every node sends what waits; reports once a second.
  void step() {
    now_s_ += kTickS;
    for (auto& [robot, node] : nodes_) {
      node->syncTeam(now_s_);
      while (std::optional<sharing::TeamDelta> d = node->nextOutgoing(now_s_))
        for (auto& [other, receiver] : nodes_)
          if (other != robot) receiver->onRemote(*d, 0, now_s_);
    }
    if (std::fmod(now_s_ + 1e-9, 1.0) < kTickS - 1e-9) {
      for (auto& [robot, node] : nodes_) {
        const auto [count, digest] = node->digest();
        sharing::PeerReport report{robot, incarnationOf(robot), count, digest, node->ownerViews()};
        for (auto& [other, receiver] : nodes_)
          if (other != robot) receiver->onPeerReport(report, now_s_);
      }
    }
    for (auto& [robot, node] : nodes_) EXPECT_EQ(node->digest(), node->scanDigest()) << "incremental digest of robot " << robot;
  }
  void quiesce(double seconds) {
    for (int i = 0; i < static_cast<int>(seconds / kTickS); ++i) step();
  }
  std::uint16_t incarnationOf(std::uint16_t robot) const { return nodes_.at(robot)->ownerView(robot).incarnation; }

  /// Every node holds the same store, and it is exactly the union of what each created.
  void expectConverged(const std::set<mapping::ComponentId>& created) {
    const auto reference = nodes_.begin()->second->digest();
    for (auto& [robot, node] : nodes_) {
      EXPECT_EQ(node->digest(), reference) << "robot " << robot;
      std::set<mapping::ComponentId> held;
      for (const mapping::GmmStore::Entry* e : node->store().all()) held.insert(e->component.id);
      EXPECT_EQ(held, created) << "robot " << robot;
    }
  }
  /// Ids a node created (its own in the store; own components are never dropped locally).
  std::set<mapping::ComponentId> ownIds(std::uint16_t robot) {
    std::set<mapping::ComponentId> ids;
    for (const mapping::GmmStore::Entry* e : node(robot).store().all())
      if (e->component.id.robot() == robot) ids.insert(e->component.id);
    return ids;
  }

 private:
  mapping::testing::SyntheticScene scene_;
  std::map<std::uint16_t, std::unique_ptr<MappingNode>> nodes_;
  double now_s_ = 0.0;
};

const Eigen::Vector3d kStart[kTeam + 1] = {{}, {3.0, 3.0, 1.5}, {3.0, 9.0, 1.5}, {16.0, 6.0, 1.5}};
const double kYaw[kTeam + 1] = {0.0, 0.2, -0.2, M_PI};

void mapSome(Team& team, std::uint16_t robot, int frames, int first = 0) {
  for (int k = first; k < first + frames; ++k) team.frame(robot, kStart[robot], kYaw[robot] + 0.25 * k);
}

TEST(MappingNodeTeam, ThreeRobotsConvergeToTheUnionOfWhatEachCreated) {
  Team team;
  for (std::uint16_t r = 1; r <= kTeam; ++r) team.start(r, 1);
  for (int k = 0; k < 4; ++k)
    for (std::uint16_t r = 1; r <= kTeam; ++r) mapSome(team, r, 1, k);
  team.quiesce(3.0);
  std::set<mapping::ComponentId> created;
  for (std::uint16_t r = 1; r <= kTeam; ++r) {
    const auto own = team.ownIds(r);
    EXPECT_GT(own.size(), 0U) << "robot " << r << " mapped nothing";
    created.insert(own.begin(), own.end());
  }
  team.expectConverged(created);
}

TEST(MappingNodeTeam, ALateJoinerCatchesUp) {
  Team team;
  team.start(1, 1);
  team.start(2, 1);
  mapSome(team, 1, 4);
  mapSome(team, 2, 4);
  team.quiesce(2.0);
  team.start(3, 1);  // hears none of the past deltas
  mapSome(team, 3, 2);
  team.quiesce(4.0);
  std::set<mapping::ComponentId> created;
  for (std::uint16_t r = 1; r <= kTeam; ++r) {
    const auto own = team.ownIds(r);
    created.insert(own.begin(), own.end());
  }
  team.expectConverged(created);
  EXPECT_GT(team.node(1).totals().resends, 0U);
}

TEST(MappingNodeTeam, ARestartedRobotRecoversFromItsCheckpointWithoutReusingIds) {
  Team team;
  for (std::uint16_t r = 1; r <= kTeam; ++r) team.start(r, 1);
  for (std::uint16_t r = 1; r <= kTeam; ++r) mapSome(team, r, 2);
  const std::string saved = sharing::StoreCheckpoint::encode(team.node(2).checkpoint());
  // Robot 2 maps more after its last checkpoint (teammates get it: its batch goes out once
  // its frames stop for batch_idle_s), then dies (SIGKILL). A batch not sent yet would be
  // lost with it (docs/sharing.md, "What can be lost").
  mapSome(team, 2, 2, 2);
  team.quiesce(1.5);
  const std::set<mapping::ComponentId> before_crash = team.ownIds(2);
  team.crash(2);
  mapSome(team, 1, 1, 2);
  team.start(2, 2);
  const sharing::StoreCheckpoint::Decoded decoded = sharing::StoreCheckpoint::decode(saved);
  ASSERT_EQ(decoded.status, sharing::StoreCheckpoint::Status::kOk);
  ASSERT_TRUE(team.node(2).restore(decoded.checkpoint));
  EXPECT_GT(team.node(2).totals().recovered_components, 0U);
  mapSome(team, 2, 2, 4);
  team.quiesce(4.0);
  std::set<mapping::ComponentId> created;
  for (std::uint16_t r = 1; r <= kTeam; ++r) {
    const auto own = team.ownIds(r);
    created.insert(own.begin(), own.end());
  }
  team.expectConverged(created);
  // Nothing of the first incarnation is lost (its last frames came back from teammates)...
  const std::set<mapping::ComponentId> after = team.ownIds(2);
  for (const mapping::ComponentId id : before_crash) EXPECT_EQ(after.count(id), 1U) << id.value;
  EXPECT_GT(team.node(2).totals().returned_components, 0U);
  // ...and the new incarnation's ids are new.
  std::size_t second = 0;
  for (const mapping::ComponentId id : after) {
    second += id.incarnation() == 2 ? 1 : 0;
    if (id.incarnation() == 1) {
      EXPECT_EQ(before_crash.count(id), 1U);
    }
  }
  EXPECT_GT(second, 0U);
}

TEST(MappingNodeTeam, ACheckpointOfAnotherRobotOrANewerIncarnationIsRefused) {
  Team team;
  team.start(1, 1);
  team.start(2, 3);
  mapSome(team, 1, 1);
  sharing::Checkpoint cp = team.node(1).checkpoint();
  EXPECT_FALSE(team.node(2).restore(cp)) << "robot 1's checkpoint";
  cp.robot = 2;
  cp.incarnation = 3;
  EXPECT_FALSE(team.node(2).restore(cp)) << "not an older incarnation";
}

}  // namespace
}  // namespace murmur::robot_agent
