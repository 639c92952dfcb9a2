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
      team_(mapping.store, merge, robot, team_size, incarnation),
      outbox_(outbox, link_bytes_per_s),
      sync_(sync, robot, incarnation) {}

mapping::FrameStats MappingNode::onFrame(const sensor::DepthImage& image, const Eigen::Vector3d& robot_position_W,
                                         std::uint64_t stamp_ns) {
  last_stamp_ns_ = stamp_ns;
  const mapping::FrameResult result = mapper_.process(image, robot_position_W, kMcSeed, team_.store());
  ++totals_.frames;
  if (result.status != mapping::FrameResult::Status::kOk) {
    ++totals_.bad_frames;
    return result.stats;
  }
  const sharing::OwnApplied applied = team_.applyOwn(result.added, result.support_increments);
  outbox_.addComponents(result.added);
  for (const sharing::SupportChange& own : applied.own_supports) outbox_.setOwnSupport(own.id, own.support);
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
  sharing::RemoteApplied applied = team_.applyRemote(delta);
  sharing::MergeResult& merged = applied.merge;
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
  // What teammates add, the grid traces: their components, then their raises, as applied.
  mapper_.traceNew(applied.inserted, kMcSeed);
  for (const sharing::SupportRaise& r : applied.raises) mapper_.traceRaise(r.component, r.from, kMcSeed);
  totals_.returned_components += applied.own_inserted;
  totals_.remote_components += applied.inserted.size() - applied.own_inserted;
  totals_.rejected += applied.invalid;
  return std::move(merged);
}

void MappingNode::onPeerReport(const sharing::PeerReport& report, double now_s) {
  if (report.robot == robot_ || report.robot == 0) return;
  sync_.onReport(report, now_s);
}

void MappingNode::syncTeam(double now_s) {
  const sharing::TeamSync::Actions actions =
      sync_.due(now_s, [&](std::uint16_t robot) {
        const auto it = team_.shapes().find(robot);
        return it != team_.shapes().end() && it->second.count() > 0;
      });
  if (actions.resend_own) {
    outbox_.addBulk(kOwnResendTag, team_.componentsOf(robot_), team_.contributionsOf(robot_), robot_);
    ++totals_.resends;
  }
  for (const std::uint16_t robot : actions.return_to) {
    outbox_.addBulk(kReturnTag | robot, team_.componentsOf(robot), team_.contributionsOf(robot), robot);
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
  if (auto it = team_.shapes().find(owner); it != team_.shapes().end()) v.components = it->second;
  v.contributions = team_.ledger().digestOf(owner);
  return v;
}

std::vector<sharing::OwnerView> MappingNode::ownerViews() const {
  std::vector<std::uint16_t> owners{robot_};
  for (const auto& [robot, shape] : team_.shapes()) owners.push_back(robot);
  for (const auto& [robot, heard] : heard_) owners.push_back(robot);
  std::sort(owners.begin(), owners.end());
  owners.erase(std::unique(owners.begin(), owners.end()), owners.end());
  std::vector<sharing::OwnerView> out;
  for (const std::uint16_t robot : owners) out.push_back(ownerView(robot));
  return out;
}

sharing::Checkpoint MappingNode::checkpoint() const {
  sharing::Checkpoint cp;
  cp.robot = robot_;
  cp.incarnation = incarnation_;
  cp.stamp_ns = last_stamp_ns_;
  team_.exportTo(cp);
  return cp;
}

bool MappingNode::restore(const sharing::Checkpoint& cp) {
  if (cp.robot != robot_ || cp.incarnation >= incarnation_) return false;
  const std::vector<mapping::GaussianComponent> inserted = team_.restore(cp);
  mapper_.traceNew(inserted, kMcSeed);
  totals_.recovered_components += inserted.size();
  // Re-announce: teammates may have missed some of them, and a late joiner has none.
  outbox_.addBulk(kOwnResendTag, team_.componentsOf(robot_), team_.contributionsOf(robot_), robot_);
  ++totals_.resends;
  return true;
}

}  // namespace murmur::robot_agent
