#include "robot_agent/dds/map_delta_codec.h"

#include <map>
#include <utility>

#include "robot_agent/mapping/pipeline/component_quantizer.h"

namespace murmur::robot_agent {

namespace cq = mapping::component_quantizer;

std::optional<msg::MapDelta> MapDeltaCodec::encode(const sharing::TeamDelta& delta) {
  msg::MapDelta m;
  m.robot(delta.sender);
  m.incarnation(delta.incarnation);
  m.seq(delta.seq);
  m.stamp_ns(delta.stamp_ns);
  m.owner_robot(delta.owner);
  m.owner_incarnation(delta.owner_incarnation);
  m.contributor(delta.contributor);
  std::vector<Eigen::Vector3f> origins;
  for (const mapping::GaussianComponent& c : delta.added) {
    if (origins.empty() || origins.back() != c.origin_W) {
      if (origins.size() == 255) return std::nullopt;
      origins.push_back(c.origin_W);
      msg::Vec3f o;
      o.x(c.origin_W.x());
      o.y(c.origin_W.y());
      o.z(c.origin_W.z());
      m.origins().push_back(o);
    }
    const std::optional<mapping::WireComponent> wire = cq::toWire(c, c.origin_W);
    if (!wire) return std::nullopt;
    msg::GmmComponent w;
    w.counter(c.id.counter());
    w.support(wire->support);
    w.mean_mm(wire->mean_mm);
    w.chol_f16(wire->chol_f16);
    w.origin(static_cast<std::uint8_t>(origins.size() - 1));
    w.flags(wire->in_range ? 1 : 0);
    m.added().push_back(w);
  }
  std::map<std::pair<std::uint16_t, std::uint16_t>, std::size_t> batch_of;
  for (const sharing::SupportChange& s : delta.supports) {
    const auto owner = std::make_pair(s.id.robot(), s.id.incarnation());
    auto [it, inserted] = batch_of.try_emplace(owner, m.support_batches().size());
    if (inserted) {
      if (m.support_batches().size() == 64) return std::nullopt;
      msg::SupportBatch batch;
      batch.owner_robot(owner.first);
      batch.owner_incarnation(owner.second);
      m.support_batches().push_back(batch);
    }
    msg::SupportUpdate u;
    u.counter(s.id.counter());
    u.support(s.support);
    m.support_batches()[it->second].updates().push_back(u);
  }
  return m;
}

DecodedDelta MapDeltaCodec::decode(const msg::MapDelta& m) {
  DecodedDelta out;
  out.delta.sender = m.robot();
  out.delta.incarnation = m.incarnation();
  out.delta.seq = m.seq();
  out.delta.stamp_ns = m.stamp_ns();
  out.delta.owner = m.owner_robot();
  out.delta.owner_incarnation = m.owner_incarnation();
  out.delta.contributor = m.contributor();
  std::vector<Eigen::Vector3f> origins;
  for (const msg::Vec3f& o : m.origins()) origins.emplace_back(o.x(), o.y(), o.z());
  for (const msg::GmmComponent& w : m.added()) {
    if (w.origin() >= origins.size() || !origins[w.origin()].allFinite()) {
      if (out.first_problem.empty()) out.first_problem = "origin index " + std::to_string(w.origin()) + " out of range";
      ++out.undecodable;
      continue;
    }
    mapping::WireComponent wire;
    wire.counter = w.counter();
    wire.support = w.support();
    wire.mean_mm = w.mean_mm();
    wire.chol_f16 = w.chol_f16();
    wire.in_range = (w.flags() & 1U) != 0;
    const auto id = mapping::ComponentId::make(out.delta.ownerRobot(), out.delta.ownerIncarnation(), w.counter());
    std::optional<mapping::GaussianComponent> c = cq::fromWire(wire, origins[w.origin()], id);
    if (!c) {
      if (out.first_problem.empty()) out.first_problem = "component " + std::to_string(w.counter()) + " is not finite or singular";
      ++out.undecodable;
      continue;
    }
    out.delta.added.push_back(*c);
  }
  for (const msg::SupportBatch& batch : m.support_batches())
    for (const msg::SupportUpdate& u : batch.updates())
      out.delta.supports.push_back(
          {mapping::ComponentId::make(batch.owner_robot(), batch.owner_incarnation(), u.counter()), u.support()});
  return out;
}

}  // namespace murmur::robot_agent
