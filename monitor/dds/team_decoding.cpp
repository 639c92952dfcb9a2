#include "monitor/dds/team_decoding.h"

#include <cmath>
#include <cstring>

#include <initializer_list>

#include <fastcdr/Cdr.h>

#include "common/wire/map_wire.h"

namespace murmur::monitor {

namespace {

constexpr std::size_t kEncapsulationBytes = 4;

/// Fast CDR's rule: a primitive of `size` bytes starts at a multiple of its size (relative to
/// the end of the encapsulation).
std::size_t advance(std::size_t offset, std::size_t size) { return offset + eprosima::fastcdr::Cdr::alignment(offset, size) + size; }

}  // namespace

MapDeltaBytes mapDeltaBytes(const msg::MapDelta& delta) {
  // Header: robot, incarnation (u16), seq (u32), stamp_ns (u64), owner_robot, owner_incarnation, contributor (u16).
  std::size_t offset = 0;
  for (std::size_t size : std::initializer_list<std::size_t>{2, 2, 4, 8, 2, 2, 2}) offset = advance(offset, size);
  offset = advance(offset, 4);  // origins' length
  for (const msg::Vec3f& o : delta.origins()) offset += msg::Vec3f::getCdrSerializedSize(o, offset);
  offset = advance(offset, 4);  // added's length
  for (const msg::GmmComponent& c : delta.added()) offset += msg::GmmComponent::getCdrSerializedSize(c, offset);
  const std::size_t supports_from = offset;
  offset = advance(offset, 4);  // support_batches' length
  for (const msg::SupportBatch& b : delta.support_batches()) offset += msg::SupportBatch::getCdrSerializedSize(b, offset);
  MapDeltaBytes out;
  out.total = static_cast<std::uint32_t>(kEncapsulationBytes + offset);
  if (delta.added().empty()) out.supports = out.total;
  else if (delta.support_batches().empty()) out.components = out.total;
  else {
    out.supports = static_cast<std::uint32_t>(offset - supports_from);
    out.components = out.total - out.supports;
  }
  return out;
}

std::vector<MapEllipse> ellipsesOf(const msg::MapDelta& delta) {
  std::vector<MapEllipse> out;
  out.reserve(delta.added().size());
  // Catch-up deltas carry another owner's components (idl/map_delta.idl: 0 = the sender's).
  const std::uint16_t owner_robot = delta.owner_robot() != 0 ? delta.owner_robot() : delta.robot();
  const std::uint16_t owner_incarnation = delta.owner_incarnation() != 0 ? delta.owner_incarnation() : delta.incarnation();
  const std::uint64_t owner = (static_cast<std::uint64_t>(owner_robot) << 48) | (static_cast<std::uint64_t>(owner_incarnation) << 32);
  for (const msg::GmmComponent& c : delta.added()) {
    if (c.origin() >= delta.origins().size()) continue;
    const msg::Vec3f& o = delta.origins()[c.origin()];
    MapEllipse e;
    e.id = owner | c.counter();
    e.robot = owner_robot;
    e.mean_W = Eigen::Vector3d(o.x(), o.y(), o.z()) +
               1e-3 * Eigen::Vector3d(c.mean_mm()[0], c.mean_mm()[1], c.mean_mm()[2]);
    const auto& h = c.chol_f16();
    Eigen::Matrix3d L = Eigen::Matrix3d::Zero();
    L(0, 0) = wire::decodeHalf(h[0]);
    L(1, 0) = wire::decodeHalf(h[1]);
    L(1, 1) = wire::decodeHalf(h[2]);
    L(2, 0) = wire::decodeHalf(h[3]);
    L(2, 1) = wire::decodeHalf(h[4]);
    L(2, 2) = wire::decodeHalf(h[5]);
    e.cov_W = L * L.transpose();
    e.in_range = (c.flags() & 1U) != 0;
    if (!e.mean_W.allFinite() || !e.cov_W.allFinite()) continue;
    out.push_back(e);
  }
  return out;
}

ViewChanges viewChangesOf(const msg::ViewDelta& delta) {
  ViewChanges out;
  for (const msg::View& v : delta.upsert()) {
    ViewMarker m;
    m.id = v.id();
    m.robot = delta.robot();
    m.p_W = Eigen::Vector3d(v.x_m(), v.y_m(), v.z_m());
    m.yaw_rad = v.yaw_rad();
    m.gain_bits = v.gain_bits();
    if (!m.p_W.allFinite() || !std::isfinite(m.yaw_rad) || !std::isfinite(m.gain_bits)) continue;
    out.upsert.push_back(m);
  }
  out.removed.assign(delta.removed().begin(), delta.removed().end());
  return out;
}

namespace {

const char* stateName(msg::RobotState state) {
  switch (state) {
    case msg::STATE_STARTING: return "starting";
    case msg::STATE_EXPLORING: return "exploring";
    case msg::STATE_DONE: return "done";
    case msg::STATE_STOPPING: return "stopping";
    case msg::STATE_FINISHED: return "finished";
  }
  return "?";
}

}  // namespace

RobotStatus statusOf(const msg::Telemetry& t) {
  RobotStatus s;
  s.robot = t.robot();
  s.incarnation = t.incarnation();
  s.tick = t.tick();
  s.stamp_s = static_cast<double>(t.stamp_ns()) * 1e-9;
  s.state = stateName(t.state());
  s.p_W = Eigen::Vector3d(t.x_m(), t.y_m(), t.z_m());
  s.yaw_rad = t.yaw_rad();
  s.components = t.components();
  s.own_components = t.own_components();
  s.views = t.views();
  s.local_entropy_bits = t.local_entropy_bits();
  s.mapping_ms = t.mapping_ms();
  s.planning_ms = t.planning_ms();
  s.frames = t.frames();
  s.points_in = t.points_in();
  s.points_novel = t.points_novel();
  s.components_created = t.components_created();
  s.map_delta_bytes = t.map_delta_bytes();
  s.view_delta_bytes = t.view_delta_bytes();
  s.telemetry_bytes = t.telemetry_bytes();
  s.novel_points_bytes = t.novel_points_bytes();
  s.raw_depth_bytes = t.raw_depth_bytes();
  s.rejected_messages = t.rejected_messages();
  s.collisions = t.collisions();
  if (!s.p_W.allFinite()) s.p_W = Eigen::Vector3d::Zero();
  return s;
}

}  // namespace murmur::monitor
