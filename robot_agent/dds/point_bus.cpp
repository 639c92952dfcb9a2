#include "robot_agent/dds/point_bus.h"

namespace murmur::robot_agent {
namespace {

msg::Vec3f toMsg(const Eigen::Vector3f& p) {
  msg::Vec3f v;
  v.x(p.x());
  v.y(p.y());
  v.z(p.z());
  return v;
}

Eigen::Vector3f fromMsg(const msg::Vec3f& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

PointBus::PointBus(dds::DdsNode& team, std::uint16_t robot)
    : robot_(robot), writer_(team, dds::Topic::kPointDelta), reader_(team, dds::Topic::kPointDelta, 1024) {}

msg::PointDelta PointBus::encode(const fulldata::PointBatch& batch) {
  msg::PointDelta m;
  m.robot(batch.robot);
  m.incarnation(batch.incarnation);
  m.seq(batch.seq);
  m.stamp_ns(batch.stamp_ns);
  m.origin_m(toMsg(batch.origin_W));
  m.hits_m().reserve(batch.hits_W.size());
  for (const Eigen::Vector3f& p : batch.hits_W) m.hits_m().push_back(toMsg(p));
  m.misses_m().reserve(batch.misses_W.size());
  for (const Eigen::Vector3f& p : batch.misses_W) m.misses_m().push_back(toMsg(p));
  return m;
}

fulldata::PointBatch PointBus::decode(const msg::PointDelta& message) {
  fulldata::PointBatch b;
  b.robot = message.robot();
  b.incarnation = message.incarnation();
  b.seq = message.seq();
  b.stamp_ns = message.stamp_ns();
  b.origin_W = fromMsg(message.origin_m());
  b.hits_W.reserve(message.hits_m().size());
  for (const msg::Vec3f& v : message.hits_m()) b.hits_W.push_back(fromMsg(v));
  b.misses_W.reserve(message.misses_m().size());
  for (const msg::Vec3f& v : message.misses_m()) b.misses_W.push_back(fromMsg(v));
  return b;
}

bool PointBus::publish(const fulldata::PointBatch& batch) { return writer_.write(encode(batch)); }

std::vector<fulldata::PointBatch> PointBus::drain() {
  std::vector<fulldata::PointBatch> out;
  for (auto& received : reader_.queue().drain()) {
    if (received.message.robot() == robot_) continue;  // our own samples come back on the shared topic
    out.push_back(decode(received.message));
  }
  return out;
}

}  // namespace murmur::robot_agent
