#include "robot_agent/app/mapping_node.h"

#include <algorithm>

#include "robot_agent/app/mc_seed.h"

namespace murmur::robot_agent {

namespace {
// Bulk lane tags: the own re-send, and one return per teammate (0x10000 | robot).
constexpr std::uint32_t kOwnResendTag = 0;
constexpr std::uint32_t kReturnTag = 0x10000;
}  // namespace

MappingNode::MappingNode(const mapping::FrameMapper::Config& mapping, const sharing::TeamMapMerger::Config& merge,
                         const sharing::MapOutbox::Config& outbox, const sharing::TeamSync::Config& sync,
                         double link_bytes_per_s, std::uint16_t robot, std::uint16_t incarnation, int team_size,
                         mapping::FrameMapper::TimeSource now_s)
    : robot_(robot),
      incarnation_(incarnation),
      mapper_(mapping, robot, incarnation, std::move(now_s)),
      merger_(merge, robot, team_size, incarnation),
      outbox_(outbox, link_bytes_per_s),
      sync_(sync, robot, incarnation) {}

void MappingNode::touch(mapping::ComponentId id) {
  const mapping::GmmStore::Entry* entry = mapper_.store().find(id);
  if (entry == nullptr) return;  // the store never erases: an unknown id was never inserted
  const std::uint64_t h = sharing::StoreDigest::hashOf(entry->component);
  auto [it, inserted] = hash_.try_emplace(id, h);
  if (inserted) {
    digest_.addHash(h);
    shapes_[id.robot()].addHash(sharing::StoreDigest::shapeHashOf(entry->component));
  } else if (it->second != h) {
    digest_.replaceHash(it->second, h);
    it->second = h;
  }
}

void MappingNode::keepTotal(mapping::ComponentId id, float total, bool raised_by_teammates) {
  const mapping::GmmStore::Entry* entry = mapper_.store().find(id);
  if (entry != nullptr && entry->component.support != total) {
    // Teammates' raises carry evidence the grid has not seen (their frames): trace it, or the
    // cells they observed stay unknown here and draw views (docs/planning.md).
    if (raised_by_teammates) {
      mapper_.raiseRemoteSupport(id, total, kMcSeed);
    } else {
      mapper_.applySupport(id, total);
    }
  }
  touch(id);
}

mapping::FrameStats MappingNode::onFrame(const sensor::DepthImage& image, const Eigen::Vector3d& robot_position_W,
                                         std::uint64_t stamp_ns) {
  last_stamp_ns_ = stamp_ns;
  const mapping::FrameResult result = mapper_.process(image, robot_position_W, kMcSeed);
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
    if (!(increment > 0.0F)) {
      keepTotal(change.id, merger_.ledger().total(change.id));
      continue;
    }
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

sharing::MergeResult MappingNode::onRemote(const sharing::TeamDelta& delta, std::uint32_t undecodable, double now_s) {
  totals_.rejected += undecodable;
  totals_.undecodable += undecodable;
  if (delta.sender == robot_) return {};  // our own delta echoed back
  sharing::MergeResult merged =
      merger_.merge(delta, [&](mapping::ComponentId id) { return mapper_.store().find(id) != nullptr; });
  std::uint32_t rejected = 0;
  for (std::uint32_t n : merged.rejected) rejected += n;
  totals_.rejected += rejected;
  if (rejected > 0 || undecodable > 0) {
    RejectCounts& counts = rejects_[delta.sender];
    for (std::size_t i = 0; i < counts.size(); ++i) counts[i] += merged.rejected[i];
  }
  if (merged.rejected_whole) return merged;  // unknown sender or oversized: not a teammate we track
  sync_.heard(delta.sender, delta.incarnation, now_s);
  auto& [heard_incarnation, heard_seq] = heard_[delta.sender];
  if (delta.incarnation > heard_incarnation) {
    heard_incarnation = delta.incarnation;
    heard_seq = delta.seq;
  } else if (delta.incarnation == heard_incarnation) {
    heard_seq = std::max(heard_seq, delta.seq);
  }
  if (!merged.new_components.empty()) {
    const mapping::RemoteResult r = mapper_.integrateRemote(merged.new_components, kMcSeed);
    const std::size_t own = static_cast<std::size_t>(std::count_if(
        merged.new_components.begin(), merged.new_components.end(), [&](const auto& c) { return c.id.robot() == robot_; }));
    totals_.returned_components += own;
    totals_.remote_components += r.inserted - std::min(r.inserted, own);
    totals_.rejected += r.invalid;
    for (const mapping::GaussianComponent& c : merged.new_components) touch(c.id);
  }
  for (const sharing::SupportChange& s : merged.support_totals) keepTotal(s.id, s.support, true);
  return merged;
}

void MappingNode::onPeerReport(const sharing::PeerReport& report, double now_s) {
  if (report.robot == robot_ || report.robot == 0) return;
  sync_.onReport(report, now_s);
}

std::vector<mapping::GaussianComponent> MappingNode::componentsOf(std::uint16_t owner) const {
  std::vector<mapping::GaussianComponent> out;
  for (const mapping::GmmStore::Entry* e : mapper_.store().all()) {
    if (e->component.id.robot() != owner) continue;
    out.push_back(e->component);
    out.back().support = merger_.ledger().contribution(e->component.id, owner);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
}

void MappingNode::syncTeam(double now_s) {
  const sharing::TeamSync::Actions actions =
      sync_.due(now_s, [&](std::uint16_t robot) { return shapes_.count(robot) > 0 && shapes_.at(robot).count() > 0; });
  if (actions.resend_own) {
    outbox_.addBulk(kOwnResendTag, componentsOf(robot_), merger_.contributionsOf(robot_), robot_);
    ++totals_.resends;
  }
  for (const std::uint16_t robot : actions.return_to) {
    outbox_.addBulk(kReturnTag | robot, componentsOf(robot), merger_.contributionsOf(robot), robot);
    ++totals_.returns;
  }
}

std::optional<sharing::TeamDelta> MappingNode::nextOutgoing(double now_s) {
  std::optional<sharing::TeamDelta> delta = outbox_.next(now_s);
  if (!delta) return delta;
  delta->sender = robot_;
  delta->incarnation = incarnation_;
  delta->seq = ++seq_;
  delta->stamp_ns = last_stamp_ns_;
  const bool bulk = delta->owner != 0 || delta->contributor != 0;
  (bulk ? totals_.resent_components : totals_.components_sent) += delta->added.size();
  (bulk ? totals_.resent_supports : totals_.supports_sent) += delta->supports.size();
  // Once nothing else waits, a teammate that merged this seq holds exactly this.
  if (outbox_.empty()) {
    const sharing::OwnerView own = ownerView(robot_);
    sync_.recordSent(delta->seq, own.components, own.contributions);
  }
  return delta;
}

sharing::OwnerView MappingNode::ownerView(std::uint16_t owner) const {
  sharing::OwnerView v;
  v.robot = owner;
  if (owner == robot_) {
    v.incarnation = incarnation_;
    v.last_seq = seq_;
  } else if (auto it = heard_.find(owner); it != heard_.end()) {
    v.incarnation = it->second.first;
    v.last_seq = it->second.second;
  }
  if (auto it = shapes_.find(owner); it != shapes_.end()) v.components = it->second;
  v.contributions = merger_.ledger().digestOf(owner);
  return v;
}

std::vector<sharing::OwnerView> MappingNode::ownerViews() const {
  std::vector<std::uint16_t> owners{robot_};
  for (const auto& [robot, shape] : shapes_) owners.push_back(robot);
  for (const auto& [robot, heard] : heard_) owners.push_back(robot);
  std::sort(owners.begin(), owners.end());
  owners.erase(std::unique(owners.begin(), owners.end()), owners.end());
  std::vector<sharing::OwnerView> out;
  for (const std::uint16_t robot : owners) out.push_back(ownerView(robot));
  return out;
}

std::pair<std::uint64_t, std::uint64_t> MappingNode::scanDigest() const {
  sharing::StoreDigest d;
  for (const mapping::GmmStore::Entry* e : mapper_.store().all()) d.add(e->component);
  return {d.count(), d.value()};
}

sharing::Checkpoint MappingNode::checkpoint() const {
  sharing::Checkpoint cp;
  cp.robot = robot_;
  cp.incarnation = incarnation_;
  cp.stamp_ns = last_stamp_ns_;
  for (const mapping::GmmStore::Entry* e : mapper_.store().all()) cp.components.push_back(e->component);
  merger_.ledger().forEach([&](mapping::ComponentId id, std::uint16_t robot, float value) {
    cp.contributions.push_back({id, robot, value});
  });
  return cp;
}

bool MappingNode::restore(const sharing::Checkpoint& cp) {
  if (cp.robot != robot_ || cp.incarnation >= incarnation_) return false;
  for (const sharing::Contribution& k : cp.contributions) merger_.restoreContribution(k.id, k.robot, k.value);
  const mapping::RemoteResult r = mapper_.integrateRemote(cp.components, kMcSeed);
  totals_.recovered_components += r.inserted;
  for (const mapping::GaussianComponent& c : cp.components) keepTotal(c.id, merger_.ledger().total(c.id));
  // Re-announce: teammates may have missed some of them, and a late joiner has none.
  outbox_.addBulk(kOwnResendTag, componentsOf(robot_), merger_.contributionsOf(robot_), robot_);
  ++totals_.resends;
  return true;
}

}  // namespace murmur::robot_agent
