// A reproducible team run without processes: three robots of the quick scenario's world map
// rendered frames along fixed paths through the mapping and sharing path a robot process runs
// (MappingNode), exchange deltas and reports in memory over a lossless link, and robot 2
// restarts from its checkpoint half-way. Every input is a function of the scenario file, so
// the store digests it prints are a fingerprint of the mapping and sharing code: a change that
// must not change behaviour must not change them (compare the printed trace before and after).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "common/config/scenario_document.h"
#include "robot_agent/app/mapping_node.h"
#include "robot_agent/mapping/pipeline/solo_map.h"
#include "robot_agent/sharing/store_checkpoint.h"
#include "robot_agent/sharing/store_digest.h"
#include "world_sim/app/world_sim_config.h"
#include "world_sim/motion/collision_checker.h"
#include "world_sim/motion/start_pose_sampler.h"
#include "world_sim/render/camera_model.h"
#include "world_sim/render/depth_renderer.h"

namespace murmur::robot_agent {
namespace {

constexpr int kTeam = 3;
constexpr double kTickS = 0.1;
constexpr int kFramesPerRobot = 60;
constexpr int kRestartAt = 30;  ///< robot 2 crashes after this many frames and restarts from its checkpoint

struct Rendered {
  Eigen::Isometry3d T_W_C;
  Eigen::Vector3d body_W;
  std::vector<std::uint16_t> depth_mm;
};

/// Every robot's frames: a turn on the spot, then a straight flight towards the world's centre
/// as far as the body fits, turning back half-way (re-observation: support raises).
struct Inputs {
  render::CameraModel camera;
  std::map<std::uint16_t, std::vector<Rendered>> frames;
};

const Inputs& inputs() {
  static const Inputs out = [] {
    Inputs in;
    const auto doc = config::ScenarioDocument::loadFile(MURMUR_SOURCE_DIR "/deploy/scenarios/experiment_quick.yaml");
    world_sim::WorldSimConfig config;
    doc.read(config);
    const scene::World world = scene::loadWorld(config.world.resolved([&](const std::string& p) { return doc.resolvePath(p); }));
    const motion::CollisionChecker checker(world.mesh, config.sim.collision);
    const std::vector<Eigen::Vector3d> starts =
        motion::StartPoseSampler::sampleInWorld(checker, world, kTeam, config.sim.start_seed, config.sim.start_sampler);
    const render::DepthRenderer renderer(world.mesh, config.sensor.render);
    in.camera = render::CameraModel::fromConfig(config.sensor.camera);
    for (std::uint16_t robot = 1; robot <= static_cast<std::uint16_t>(starts.size()); ++robot) {
      Eigen::Vector3d p = starts[robot - 1];
      const Eigen::Vector3d centre = world.bounds_W.center();
      const double heading = std::atan2(centre.y() - p.y(), centre.x() - p.x());
      std::vector<Rendered>& frames = in.frames[robot];
      for (int k = 0; k < kFramesPerRobot; ++k) {
        double yaw = heading;
        if (k < 24) {
          yaw = heading + 2.0 * std::numbers::pi * k / 24.0;
        } else {
          const Eigen::Vector3d step(0.1 * std::cos(heading), 0.1 * std::sin(heading), 0.0);
          if (k < 42 && !checker.sweep(p, p + step).collided) p += step;
          if (k >= 42) yaw = heading + std::numbers::pi * (k - 42) / 18.0;
        }
        Rendered r;
        r.body_W = p;
        r.T_W_C = render::bodyPose(p, yaw) * in.camera.T_B_C;
        r.depth_mm.assign(in.camera.pixelCount(), 0);
        renderer.render(in.camera, r.T_W_C, r.depth_mm, config.sensor.noise_seed + 1000 * robot + k);
        frames.push_back(std::move(r));
      }
    }
    return in;
  }();
  return out;
}

sensor::DepthImage viewOf(const Rendered& r);

/// The team in memory, as test_mapping_node_team wires it.
class Team {
 public:
  void start(std::uint16_t robot, std::uint16_t incarnation) {
    nodes_[robot] = std::make_unique<MappingNode>(mapping::FrameMapper::Config{}, sharing::TeamMapMerger::Config{},
                                                  sharing::MapOutbox::Config{}, sharing::TeamSync::Config{}, 0.0, robot,
                                                  incarnation, kTeam, mapping::FrameMapper::TimeSource{});
    incarnations_[robot] = incarnation;
  }
  void crash(std::uint16_t robot) { nodes_.erase(robot); }
  MappingNode& node(std::uint16_t robot) { return *nodes_.at(robot); }

  void frame(std::uint16_t robot, const Rendered& r) {
    node(robot).onFrame(viewOf(r), r.body_W, static_cast<std::uint64_t>(now_s_ * 1e9));
  }
  void step() {
    now_s_ += kTickS;
    ++ticks_;
    for (auto& [robot, node] : nodes_) {
      node->syncTeam(now_s_);
      while (std::optional<sharing::TeamDelta> d = node->nextOutgoing(now_s_))
        for (auto& [other, receiver] : nodes_)
          if (other != robot) receiver->onRemote(*d, 0, now_s_);
    }
    if (ticks_ % 10 == 0) {
      for (auto& [robot, node] : nodes_) {
        const auto [count, digest] = node->digest();
        const sharing::PeerReport report{robot, incarnations_.at(robot), count, digest, node->ownerViews()};
        for (auto& [other, receiver] : nodes_)
          if (other != robot) receiver->onPeerReport(report, now_s_);
      }
    }
    for (auto& [robot, node] : nodes_) EXPECT_EQ(node->digest(), node->scanDigest()) << "robot " << robot;
  }
  /// One entry per robot: (count, digest) of the store and the local grid's entropy (hex float: every bit).
  std::string digests() {
    std::string line;
    for (auto& [robot, node] : nodes_) {
      const auto [count, digest] = node->digest();
      char buf[96];
      std::snprintf(buf, sizeof buf, " r%u=%llu:%016llx grid %a", robot, static_cast<unsigned long long>(count),
                    static_cast<unsigned long long>(digest), node->mapper().grid().totalEntropyBits());
      line += buf;
    }
    return line;
  }
  const std::map<std::uint16_t, std::unique_ptr<MappingNode>>& nodes() const { return nodes_; }

 private:
  std::map<std::uint16_t, std::unique_ptr<MappingNode>> nodes_;
  std::map<std::uint16_t, std::uint16_t> incarnations_;
  double now_s_ = 0.0;
  int ticks_ = 0;
};

/// The view of one rendered frame.
sensor::DepthImage viewOf(const Rendered& r) { return {inputs().camera, r.depth_mm, r.T_W_C}; }

TEST(TeamDigestReplay, OneRobotAloneMapsItsFramesAndPrintsItsDigest) {
  const Inputs& in = inputs();
  ASSERT_EQ(in.frames.size(), static_cast<std::size_t>(kTeam));
  mapping::SoloMap mapper(mapping::FrameMapper::Config{}, 1, 1);
  for (const Rendered& r : in.frames.at(1)) mapper.process(viewOf(r), r.body_W, 1);
  sharing::StoreDigest digest;
  for (const mapping::GmmStore::Entry* e : mapper.store().all()) digest.add(e->component);
  std::printf("solo: %llu:%016llx grid %a\n", static_cast<unsigned long long>(digest.count()),
              static_cast<unsigned long long>(digest.value()), mapper.grid().totalEntropyBits());
  EXPECT_GT(digest.count(), 0U);
}

TEST(TeamDigestReplay, ThreeRobotsOfTheQuickScenarioConvergeAndPrintTheirDigests) {
  const Inputs& in = inputs();
  ASSERT_EQ(in.frames.size(), static_cast<std::size_t>(kTeam));
  Team team;
  for (std::uint16_t r = 1; r <= kTeam; ++r) team.start(r, 1);
  std::string saved;
  std::string trace;
  for (int k = 0; k < kFramesPerRobot; ++k) {
    if (k == kRestartAt) {
      team.crash(2);
      team.start(2, 2);
      const sharing::StoreCheckpoint::Decoded decoded = sharing::StoreCheckpoint::decode(saved);
      ASSERT_EQ(decoded.status, sharing::StoreCheckpoint::Status::kOk);
      ASSERT_TRUE(team.node(2).restore(decoded.checkpoint));
    }
    for (std::uint16_t r = 1; r <= kTeam; ++r) team.frame(r, in.frames.at(r)[static_cast<std::size_t>(k)]);
    team.step();
    if (k == kRestartAt - 5) saved = sharing::StoreCheckpoint::encode(team.node(2).checkpoint());
    if (k % 10 == 9) trace += "frame " + std::to_string(k + 1) + ":" + team.digests() + "\n";
  }
  for (int i = 0; i < 60; ++i) team.step();  // quiet: batches, held supports and catch-ups go out
  trace += "quiet:" + team.digests() + "\n";
  std::printf("%s", trace.c_str());
  RecordProperty("digest_trace", trace);
  const auto reference = team.nodes().begin()->second->digest();
  EXPECT_GT(reference.first, 0U);
  for (const auto& [robot, node] : team.nodes()) EXPECT_EQ(node->digest(), reference) << "robot " << robot;
}

}  // namespace
}  // namespace murmur::robot_agent
