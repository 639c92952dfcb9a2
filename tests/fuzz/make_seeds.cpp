// Writes the CDR and checkpoint seeds of tests/fuzz/corpus (run once, output committed):
//   fuzz_make_seeds <corpus dir>
// Text seeds (scenario, SDF, meshes) are written by hand and live next to these.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "idl/clockPubSubTypes.h"
#include "idl/depth_framePubSubTypes.h"
#include "idl/map_deltaPubSubTypes.h"
#include "idl/point_deltaPubSubTypes.h"
#include "idl/telemetryPubSubTypes.h"
#include "idl/trajectory_cmdPubSubTypes.h"
#include "idl/view_deltaPubSubTypes.h"
#include "robot_agent/sharing/store_checkpoint.h"

namespace {

namespace fs = std::filesystem;
using namespace murmur;  // NOLINT: a tool's main file

void writeBytes(const fs::path& path, const void* data, std::size_t size) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  std::printf("%s (%zu bytes)\n", path.c_str(), size);
}

template <class PubSub, class Message>
void writeCdr(const fs::path& dir, const std::string& name, Message m) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  if (!type.serialize(&m, &payload)) {
    std::fprintf(stderr, "cannot serialize %s\n", name.c_str());
    return;
  }
  writeBytes(dir / name, payload.data, payload.length);
}

msg::Pose pose() {
  msg::Pose p;
  p.position_m().x(1.0F);
  p.position_m().y(2.0F);
  p.position_m().z(0.5F);
  p.qw(1.0F);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds <corpus dir>\n");
    return 2;
  }
  const fs::path root = argv[1];

  msg::Clock clock;
  clock.tick(3);
  clock.stamp_ns(300000000);
  clock.camera_tick(true);
  clock.live_robots({1, 2, 3});
  writeCdr<msg::ClockPubSubType>(root / "cdr_clock", "seed_tick", clock);
  writeCdr<msg::ClockPubSubType>(root / "cdr_clock", "seed_empty", msg::Clock{});

  msg::Ack ack;
  ack.robot(2);
  ack.incarnation(1);
  ack.tick(3);
  writeCdr<msg::AckPubSubType>(root / "cdr_ack", "seed_ack", ack);

  msg::DepthFrame frame;
  frame.robot(1);
  frame.tick(2);
  frame.T_W_B(pose());
  frame.T_W_C(pose());
  frame.fx(4.0F);
  frame.fy(4.0F);
  frame.cx(2.0F);
  frame.cy(1.5F);
  frame.max_range_m(5.0F);
  frame.width(4);
  frame.height(3);
  frame.depth_mm({1000, 1200, 0, 900, 1000, 1100, 1300, 0, 950, 1000, 1050, 1075});
  writeCdr<msg::DepthFramePubSubType>(root / "cdr_depth_frame", "seed_4x3", frame);

  msg::TrajectoryCmd cmd;
  cmd.robot(1);
  cmd.seq(4);
  cmd.tick(10);
  msg::PolySegment segment;
  segment.duration_s(1.5F);
  segment.cx()[0] = 1.0F;
  segment.cx()[1] = 0.5F;
  cmd.segments({segment, segment});
  writeCdr<msg::TrajectoryCmdPubSubType>(root / "cdr_trajectory_cmd", "seed_two_segments", cmd);

  msg::MapDelta delta;
  delta.robot(2);
  delta.incarnation(1);
  delta.seq(1);
  delta.stamp_ns(100000000);
  msg::Vec3f origin;
  origin.x(1.0F);
  origin.z(1.0F);
  delta.origins({origin});
  msg::GmmComponent c;
  c.counter(1);
  c.support(40.0F);
  c.mean_mm()[0] = 1000;
  c.mean_mm()[2] = -200;
  c.chol_f16()[0] = 0x2E66;  // 0.1 m in IEEE half
  c.chol_f16()[2] = 0x2E66;
  c.chol_f16()[5] = 0x2A66;  // 0.05 m
  c.flags(1);
  msg::GmmComponent c2 = c;
  c2.counter(2);
  c2.flags(0);
  delta.added({c, c2});
  msg::SupportBatch batch;
  batch.owner_robot(2);
  batch.owner_incarnation(1);
  msg::SupportUpdate update;
  update.counter(1);
  update.support(55.0F);
  batch.updates({update});
  delta.support_batches({batch});
  writeCdr<msg::MapDeltaPubSubType>(root / "cdr_map_delta", "seed_two_components", delta);

  msg::ViewDelta views;
  views.robot(2);
  views.incarnation(1);
  views.seq(1);
  msg::View view;
  view.id((std::uint64_t{2} << 48) | (std::uint64_t{1} << 32) | 5U);
  view.x_m(1.0F);
  view.y_m(2.0F);
  view.z_m(1.0F);
  view.yaw_rad(0.5F);
  view.gain_bits(12.0F);
  views.upsert({view});
  views.removed({(std::uint64_t{2} << 48) | (std::uint64_t{1} << 32) | 3U});
  writeCdr<msg::ViewDeltaPubSubType>(root / "cdr_view_delta", "seed_one_view", views);

  msg::PointDelta points;
  points.robot(1);
  points.seq(1);
  points.hits_m({origin, origin});
  points.misses_m({origin});
  writeCdr<msg::PointDeltaPubSubType>(root / "cdr_point_delta", "seed_points", points);

  msg::Telemetry telemetry;
  telemetry.robot(1);
  telemetry.tick(5);
  telemetry.state(msg::STATE_EXPLORING);
  telemetry.components(10);
  writeCdr<msg::TelemetryPubSubType>(root / "cdr_telemetry", "seed_exploring", telemetry);

  sharing::Checkpoint checkpoint;
  checkpoint.robot = 1;
  checkpoint.incarnation = 2;
  checkpoint.stamp_ns = 5000;
  mapping::GaussianComponent g;
  g.id = mapping::ComponentId{(std::uint64_t{1} << 48) | (std::uint64_t{1} << 32) | 7U};
  g.support = 12.0F;
  checkpoint.components = {g};
  checkpoint.contributions = {sharing::Contribution{g.id, 1, 12.0F}};
  const std::string bytes = sharing::StoreCheckpoint::encode(checkpoint);
  writeBytes(root / "store_checkpoint" / "seed_one_component", bytes.data(), bytes.size());
  return 0;
}
