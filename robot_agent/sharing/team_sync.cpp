#include "robot_agent/sharing/team_sync.h"

#include <algorithm>

namespace murmur::sharing {

TeamSync::TeamSync(Config config, std::uint16_t self, std::uint16_t incarnation)
    : config_(config), self_(self), incarnation_(incarnation) {}

void TeamSync::recordSent(std::uint32_t seq, const StoreDigest& own_components, const StoreDigest& own_contributions) {
  snapshots_.push_back({seq, own_components, own_contributions});
  while (snapshots_.size() > static_cast<std::size_t>(config_.snapshots)) snapshots_.pop_front();
}

void TeamSync::heard(std::uint16_t robot, std::uint16_t incarnation, double now_s) {
  if (robot == self_) return;
  Peer& p = peers_[robot];
  if (incarnation <= p.incarnation) return;
  p.incarnation = incarnation;
  p.join_at_s = now_s + config_.join_delay_s;
  p.mismatch_since_s = -1.0;
  p.interval_s = config_.min_interval_s;
}

void TeamSync::onReport(const PeerReport& report, double now_s) {
  if (report.robot == self_) return;
  heard(report.robot, report.incarnation, now_s);
  Peer& p = peers_[report.robot];
  if (report.incarnation != p.incarnation) return;  // a stale report of an older incarnation
  const auto found = std::find_if(report.views.begin(), report.views.end(), [&](const OwnerView& v) { return v.robot == self_; });
  // No view of us at all: it merged nothing of ours (everything we sent before discovery
  // matched it was lost); judged as stuck behind at seq 0 once we sent something.
  const OwnerView none{self_, incarnation_, 0, {}, {}};
  const OwnerView* view = found == report.views.end() ? &none : &*found;
  if (view->incarnation != incarnation_) return;  // it has not heard this incarnation yet
  // Stuck behind: it last merged a seq older than the newest snapshot and has not moved on
  // for grace_s. What came after was lost for good (a partition outlasting the leases ends the
  // reliable repairs), and it may sit at a seq without a snapshot: judge it as a mismatch.
  const std::uint32_t latest = snapshots_.empty() ? 0 : snapshots_.back().seq;
  if (view->last_seq >= latest) {
    p.behind_since_s = -1.0;
  } else if (view->last_seq != p.reported_seq || p.behind_since_s < 0.0) {
    p.behind_since_s = now_s;
  }
  p.reported_seq = view->last_seq;
  const bool stuck = p.behind_since_s >= 0.0 && now_s - p.behind_since_s >= config_.grace_s;
  if (stuck) {
    if (p.mismatch_since_s < 0.0) p.mismatch_since_s = p.behind_since_s;
    return;
  }
  const auto snap = std::find_if(snapshots_.begin(), snapshots_.end(), [&](const Snapshot& s) { return s.seq == view->last_seq; });
  if (snap == snapshots_.end()) return;  // sent while more waited: nothing exact to compare with
  const bool agree = snap->components == view->components && snap->contributions == view->contributions;
  if (agree) {
    p.mismatch_since_s = -1.0;
    p.interval_s = config_.min_interval_s;
  } else if (p.mismatch_since_s < 0.0) {
    p.mismatch_since_s = now_s;
  }
}

TeamSync::Actions TeamSync::due(double now_s, const std::function<bool(std::uint16_t)>& holds_data_of) {
  Actions actions;
  for (auto& [robot, p] : peers_) {
    if (p.join_at_s >= 0.0 && now_s >= p.join_at_s) {
      p.join_at_s = -1.0;
      actions.resend_own = true;
      // Only a restart has something to get back (a first incarnation owns nothing yet).
      if (p.incarnation > 1 && holds_data_of(robot)) actions.return_to.push_back(robot);
    }
    if (p.mismatch_since_s >= 0.0 && now_s - p.mismatch_since_s >= config_.grace_s && now_s - p.last_resend_s >= p.interval_s) {
      actions.resend_own = true;
      ++mismatch_resends_;
      p.last_resend_s = now_s;
      p.mismatch_since_s = now_s;  // judge again on reports after this re-send
      p.interval_s = std::min(config_.max_interval_s, 2.0 * p.interval_s);
    }
  }
  resends_ += actions.resend_own ? 1 : 0;
  returns_ += actions.return_to.size();
  return actions;
}

}  // namespace murmur::sharing
