// Map bytes at the sender with and without the support threshold (docs/sharing.md, "Support
// threshold"), on a reproducible input: frames of the AWS small warehouse rendered along a free
// aisle up and back down (the way back re-observes what the way up mapped: support updates)
// and a turn on the spot, mapped by MappingNode as robot 1 does in a run. A teammate's ledger
// takes every delta; once the robot is quiet for a flush period its contributions must equal
// the robot's own exactly, with the threshold as without it.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <numbers>

#include "robot_agent/app/mapping_node.h"
#include "robot_agent/sharing/support_ledger.h"
#include "tests/support/shared_data.h"
#include "world_sim/render/camera_model.h"
#include "world_sim/render/depth_renderer.h"
#include "world_sim/scene/world_config.h"

namespace murmur::robot_agent {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRateHz = 10.0;

struct Frame {
  Eigen::Isometry3d T_W_C;
  Eigen::Vector3d body_W;
  std::vector<std::uint16_t> depth_mm;
};

struct Frames {
  render::CameraModel camera;
  std::vector<Frame> frames;
};

const Frames& frames() {
  static const Frames out = [] {
    Frames f;
    const std::string path = testing::sharedDataDir() + "/worlds/aws_small_warehouse/worlds/small_warehouse.world";
    if (!std::filesystem::exists(path)) return f;
    scene::WorldConfig wc;
    wc.kind = scene::WorldKind::kSdf;
    wc.path = path;
    const scene::World world = scene::loadWorld(wc);
    const render::DepthRenderer renderer(world.mesh, render::DepthRenderer::Config{});
    f.camera = render::CameraModel::fromConfig(render::CameraModel::Config{});  // the default 160x120, 10 m
    const auto render = [&](const Eigen::Vector3d& p, double yaw) {
      Frame fr;
      fr.body_W = p;
      fr.T_W_C = render::bodyPose(p, yaw) * f.camera.T_B_C;
      fr.depth_mm.assign(f.camera.pixelCount(), 0);
      renderer.render(f.camera, fr.T_W_C, fr.depth_mm);
      f.frames.push_back(std::move(fr));
    };
    // The free aisle x = 0.75 m of bench_mapping_pipeline, at 1 m/s and 10 Hz, up and back.
    for (double y = -8.0; y <= 7.0 + 1e-9; y += 0.1) render({0.75, y, 1.2}, 0.5 * kPi);
    for (double y = 7.0; y >= -8.0 - 1e-9; y -= 0.1) render({0.75, y, 1.2}, -0.5 * kPi);
    for (int k = 0; k < 32; ++k) render({0.75, -8.0, 1.2}, -0.5 * kPi + 2.0 * kPi * k / 32.0);
    return f;
  }();
  return out;
}

struct Measured {
  sharing::MapOutbox::SentBytes sent;
  std::uint64_t novel_points_bytes = 0;
  std::uint64_t raw_depth_bytes = 0;
  std::size_t components = 0;
  bool exact = false;
};

Measured run(double threshold, int batch_frames) {
  const Frames& f = frames();
  sharing::MapOutbox::Config outbox;
  outbox.support_min_relative_change = threshold;
  outbox.batch_frames = batch_frames;
  double now_s = 0.0;  // wall time of the robot: 10 Hz frames
  MappingNode node(mapping::FrameMapper::Config{}, sharing::TeamMapMerger::Config{}, outbox, sharing::TeamSync::Config{}, 0.0,
                   1, 1, 3, [&] { return now_s; });
  sharing::SupportLedger teammate;  // what a teammate holds of robot 1's contributions
  const auto deliver = [&] {
    while (std::optional<sharing::TeamDelta> d = node.nextOutgoing(now_s)) {
      for (const mapping::GaussianComponent& c : d->added) teammate.setContribution(c.id, 1, c.support);
      for (const sharing::SupportChange& s : d->supports) teammate.setContribution(s.id, 1, s.support);
    }
  };
  std::uint64_t stamp_ns = 0;
  for (const Frame& fr : f.frames) {
    node.onFrame(sensor::DepthImage{f.camera, fr.depth_mm, fr.T_W_C}, fr.body_W, stamp_ns);
    deliver();
    now_s += 1.0 / kRateHz;
    stamp_ns += static_cast<std::uint64_t>(1e9 / kRateHz);
  }
  for (int k = 0; k < 30; ++k) {  // quiet: 3 s, more than one flush period
    now_s += 0.1;
    deliver();
  }
  Measured m;
  m.sent = node.outbox().sent();
  m.novel_points_bytes = node.totals().novel_points_bytes;
  m.raw_depth_bytes = node.totals().raw_depth_bytes;
  m.components = node.ownComponents();
  m.exact = node.outbox().empty() && teammate.digestOf(1) == node.ownerView(1).contributions;
  return m;
}

std::uint64_t mapBytes(const Measured& m) { return m.sent.overhead_bytes + m.sent.component_bytes + m.sent.support_bytes; }

TEST(SupportThreshold, CutsMapBytesOnRenderedFramesAndConvergesExactly) {
  if (frames().frames.empty()) GTEST_SKIP() << "AWS small warehouse not found under " << testing::sharedDataDir();
  const sharing::MapOutbox::Config defaults;
  const Measured every = run(0.0, 1);                                   // session 3: every change, a delta per frame
  const Measured held = run(defaults.support_min_relative_change, 1);   // session 4: the threshold
  const Measured batched = run(defaults.support_min_relative_change, defaults.batch_frames);  // now
  EXPECT_TRUE(batched.exact) << "batched: the teammate still ends with every contribution exactly";
  EXPECT_EQ(batched.components, every.components);
  EXPECT_LE(batched.sent.deltas * 8, held.sent.deltas) << "about a delta per 10 frames";
  EXPECT_LT(mapBytes(batched), mapBytes(held));
  EXPECT_TRUE(every.exact);
  EXPECT_TRUE(held.exact) << "after a quiet flush period the teammate holds every contribution exactly";
  EXPECT_EQ(held.components, every.components) << "the threshold changes what is sent, not the map";
  EXPECT_LT(held.sent.supports * 4, every.sent.supports * 3) << "at least a quarter of the support updates are skipped";
  EXPECT_LT(mapBytes(held), mapBytes(every));
  for (const auto& [name, m] : {std::pair{"every_change", every}, std::pair{"threshold", held}, std::pair{"batched", batched}}) {
    const std::string p = std::string(name) + "_";
    RecordProperty(p + "deltas", std::to_string(m.sent.deltas));
    RecordProperty(p + "header_bytes", std::to_string(m.sent.overhead_bytes));
    RecordProperty(p + "component_bytes", std::to_string(m.sent.component_bytes));
    RecordProperty(p + "support_bytes", std::to_string(m.sent.support_bytes));
    RecordProperty(p + "supports", std::to_string(m.sent.supports));
    RecordProperty(p + "novel_over_map", std::to_string(static_cast<double>(m.novel_points_bytes) / mapBytes(m)));
    RecordProperty(p + "raw_over_map", std::to_string(static_cast<double>(m.raw_depth_bytes) / mapBytes(m)));
    std::printf("%s: %zu components; %llu deltas: headers %llu B, components %llu B, supports %llu B (%llu sent); "
                "novel points %llu B (%.1fx), raw depth %llu B (%.0fx)\n",
                name, m.components, static_cast<unsigned long long>(m.sent.deltas),
                static_cast<unsigned long long>(m.sent.overhead_bytes), static_cast<unsigned long long>(m.sent.component_bytes),
                static_cast<unsigned long long>(m.sent.support_bytes), static_cast<unsigned long long>(m.sent.supports),
                static_cast<unsigned long long>(m.novel_points_bytes), static_cast<double>(m.novel_points_bytes) / mapBytes(m),
                static_cast<unsigned long long>(m.raw_depth_bytes), static_cast<double>(m.raw_depth_bytes) / mapBytes(m));
  }
}

}  // namespace
}  // namespace murmur::robot_agent
