#include "robot_agent/app/mapping_node.h"

#include "robot_agent/sharing/store_digest.h"

namespace murmur::robot_agent {

namespace {
// One seed for every frame: a refilled slab then equals a fresh rebuild (Fig. 3).
constexpr std::uint64_t kMcSeed = 0x6d75726d7572ULL;
}  // namespace

MappingNode::MappingNode(const mapping::FrameMapper::Config& mapping, const sharing::TeamMapMerger::Config& merge,
                         const sharing::MapOutbox::Config& outbox, double link_bytes_per_s, std::uint16_t robot,
                         std::uint16_t incarnation, int team_size, mapping::FrameMapper::TimeSource now_s)
    : robot_(robot),
      incarnation_(incarnation),
      mapper_(mapping, robot, incarnation, std::move(now_s)),
      merger_(merge, robot, team_size),
      outbox_(outbox, link_bytes_per_s) {}

void MappingNode::keepTotal(mapping::ComponentId id, float total) {
  const mapping::GmmStore::Entry* entry = mapper_.store().find(id);
  if (entry != nullptr && entry->component.support != total) mapper_.applySupport(id, total);
}

mapping::FrameStats MappingNode::onFrame(const mapping::DepthFrameView& frame, const Eigen::Isometry3d& T_W_C,
                                         const Eigen::Vector3d& robot_position_W, std::uint64_t stamp_ns) {
  last_stamp_ns_ = stamp_ns;
  const mapping::FrameResult result = mapper_.process(frame, T_W_C, robot_position_W, kMcSeed);
  ++totals_.frames;
  if (result.status != mapping::FrameResult::Status::kOk) {
    ++totals_.bad_frames;
    return result.stats;
  }
  for (const sharing::SupportChange& total : merger_.recordOwnComponents(result.added)) keepTotal(total.id, total.support);
  outbox_.addComponents(result.added);
  for (const mapping::SupportChange& change : result.support_changes) {
    // The store holds the team total; what rose is this robot's own contribution.
    const float increment = change.support - merger_.ledger().total(change.id);
    if (!(increment > 0.0F)) continue;
    const std::vector<sharing::SupportChange> totals = merger_.recordOwnRaises({{change.id, increment}});
    keepTotal(change.id, totals.front().support);
    outbox_.setOwnSupport(change.id, merger_.ownContribution(change.id));
  }
  const mapping::FrameStats& s = result.stats;
  totals_.points_in += s.points_in;
  totals_.points_novel += s.novel;
  totals_.points_matched += s.matched;
  totals_.components_created += s.new_components;
  totals_.novel_points_bytes += s.novel_points_bytes;
  totals_.raw_depth_bytes += s.raw_depth_bytes;
  totals_.last_mapping_ms = 1000.0 * s.timings.total_s;
  totals_.last_timings = s.timings;
  return s;
}

sharing::MergeResult MappingNode::onRemote(const sharing::TeamDelta& delta, std::uint32_t undecodable) {
  totals_.rejected += undecodable;
  if (delta.sender == robot_) return {};  // our own delta echoed back
  sharing::MergeResult merged =
      merger_.merge(delta, [&](mapping::ComponentId id) { return mapper_.store().find(id) != nullptr; });
  for (std::uint32_t n : merged.rejected) totals_.rejected += n;
  if (!merged.new_components.empty()) {
    const mapping::RemoteResult r = mapper_.integrateRemote(merged.new_components, kMcSeed);
    totals_.remote_components += r.inserted;
    totals_.rejected += r.invalid;
  }
  for (const sharing::SupportChange& s : merged.support_totals) keepTotal(s.id, s.support);
  return merged;
}

std::optional<sharing::TeamDelta> MappingNode::nextOutgoing(double now_s) {
  std::optional<sharing::TeamDelta> delta = outbox_.next(now_s);
  if (!delta) return delta;
  delta->sender = robot_;
  delta->incarnation = incarnation_;
  delta->seq = ++seq_;
  delta->stamp_ns = last_stamp_ns_;
  return delta;
}

std::pair<std::uint64_t, std::uint64_t> MappingNode::digest() const {
  sharing::StoreDigest d;
  for (const mapping::GmmStore::Entry* e : mapper_.store().all()) d.add(e->component);
  return {d.count(), d.value()};
}

std::size_t MappingNode::ownComponents() const {
  std::size_t n = 0;
  for (const mapping::GmmStore::Entry* e : mapper_.store().all()) n += e->component.id.robot() == robot_ ? 1 : 0;
  return n;
}

}  // namespace murmur::robot_agent
