#include "robot_agent/dds/view_delta_codec.h"

#include <cmath>

namespace murmur::robot_agent {

namespace {
constexpr double kLn2 = 0.69314718055994530942;
}

msg::ViewDelta ViewDeltaCodec::encode(const planning::ViewLibraryDelta& delta) {
  msg::ViewDelta m;
  m.robot(delta.robot);
  m.incarnation(delta.incarnation);
  m.seq(delta.seq);
  m.stamp_ns(delta.stamp_ns);
  for (const planning::LibraryView& v : delta.upsert) {
    if (m.upsert().size() == 4096) break;  // IDL bound; the library never has that many changes per replan
    msg::View w;
    w.id(v.id.value);
    w.x_m(static_cast<float>(v.pose.position_W.x()));
    w.y_m(static_cast<float>(v.pose.position_W.y()));
    w.z_m(static_cast<float>(v.pose.position_W.z()));
    w.yaw_rad(static_cast<float>(v.pose.yaw_rad));
    w.gain_bits(static_cast<float>(v.gain_nats / kLn2));
    m.upsert().push_back(w);
  }
  for (const planning::ViewId& id : delta.removed) {
    if (m.removed().size() == 4096) break;
    m.removed().push_back(id.value);
  }
  return m;
}

planning::ViewLibraryDelta ViewDeltaCodec::decode(const msg::ViewDelta& m, std::uint32_t& rejected) {
  planning::ViewLibraryDelta d;
  d.robot = m.robot();
  d.incarnation = m.incarnation();
  d.seq = m.seq();
  d.stamp_ns = m.stamp_ns();
  for (const msg::View& w : m.upsert()) {
    if (!std::isfinite(w.x_m()) || !std::isfinite(w.y_m()) || !std::isfinite(w.z_m()) || !std::isfinite(w.yaw_rad()) ||
        !std::isfinite(w.gain_bits()) || w.gain_bits() < 0.0F) {
      ++rejected;
      continue;
    }
    planning::LibraryView v;
    v.id = planning::ViewId{w.id()};
    v.pose.position_W = Eigen::Vector3d(w.x_m(), w.y_m(), w.z_m());
    v.pose.yaw_rad = w.yaw_rad();
    v.gain_nats = static_cast<double>(w.gain_bits()) * kLn2;
    d.upsert.push_back(v);
  }
  for (std::uint64_t id : m.removed()) d.removed.push_back(planning::ViewId{id});
  return d;
}

}  // namespace murmur::robot_agent
