#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <vector>

#include "common/config/config_issues.h"
#include "robot_agent/sharing/store_digest.h"

namespace murmur::sharing {

/// A robot's view of one owner's data, as reported in its telemetry.
struct OwnerView {
  std::uint16_t robot = 0;        ///< the owner (and contributor)
  std::uint16_t incarnation = 0;  ///< the owner's newest incarnation heard (0 = none)
  std::uint32_t last_seq = 0;     ///< last delta merged from that incarnation (0 = none)
  StoreDigest components;         ///< shapes (no supports) of the owner's components held, all incarnations
  StoreDigest contributions;      ///< the owner's support contributions held
};

/// A teammate's report (its telemetry, decoded).
struct PeerReport {
  std::uint16_t robot = 0;
  std::uint16_t incarnation = 0;
  std::uint64_t store_count = 0;   ///< components in its store
  std::uint64_t store_digest = 0;  ///< StoreDigest of its whole store
  std::vector<OwnerView> views;    ///< one per owner it holds data of, itself included
  bool stopping = false;           ///< sent after its final tick (draining or drained)
};

/// Decides when a robot re-sends its own map to the team and returns a restarted teammate's
/// data to it (the catch-up exchange, docs/sharing.md): (1) a teammate heard in a new
/// incarnation (late join, restart) gets, after a short delay, this robot's own components
/// and contributions, and, if it is a restart, its own older data as this robot holds it;
/// (2) a teammate whose reported view of this robot's data differs from what this robot had
/// sent by the same delta seq, for longer than a grace period, triggers a re-send, with
/// exponential back-off (a peer that never agrees costs bounded traffic); so does a teammate
/// stuck behind the newest snapshot for longer than the grace period (what followed was lost
/// for good). Pure: time is passed in.
class TeamSync {
 public:
  struct Config {
    double join_delay_s = 1.0;       ///< wait after hearing a new incarnation (discovery settles)
    double grace_s = 3.0;            ///< a mismatch must last this long before a re-send
    double min_interval_s = 5.0;     ///< first back-off between mismatch-driven re-sends
    double max_interval_s = 60.0;    ///< longest back-off
    int snapshots = 512;             ///< sent-state snapshots kept (by delta seq)

    template <class V>
    void visitFields(V& v) {
      v("join_delay_s", join_delay_s);
      v("grace_s", grace_s);
      v("min_interval_s", min_interval_s);
      v("max_interval_s", max_interval_s);
      v("snapshots", snapshots);
    }
    void validate(config::Issues& issues) const {
      issues.check(join_delay_s >= 0.0, "join_delay_s", "must be >= 0");
      issues.check(grace_s >= 0.0, "grace_s", "must be >= 0");
      issues.check(min_interval_s > 0.0, "min_interval_s", "must be > 0");
      issues.check(max_interval_s >= min_interval_s, "max_interval_s", "must be >= min_interval_s");
      issues.check(snapshots >= 1, "snapshots", "must be >= 1");
    }
  };

  /// What to do now.
  struct Actions {
    bool resend_own = false;                 ///< queue own components and contributions
    std::vector<std::uint16_t> return_to;    ///< queue these robots' own data back to them
  };

  TeamSync(Config config, std::uint16_t self, std::uint16_t incarnation);

  /// After publishing own delta `seq`: pass the own digests when nothing else waits to be
  /// sent (they are then exactly what a teammate holds once it merged `seq`).
  void recordSent(std::uint32_t seq, const StoreDigest& own_components, const StoreDigest& own_contributions);
  /// A teammate was heard (a delta or telemetry) in `incarnation`.
  void heard(std::uint16_t robot, std::uint16_t incarnation, double now_s);
  /// A teammate's report.
  void onReport(const PeerReport& report, double now_s);
  /// What is due at `now_s`. `holds_data_of(robot)` tells whether this robot holds any of
  /// that robot's components (a restarted robot gets a return only then).
  Actions due(double now_s, const std::function<bool(std::uint16_t)>& holds_data_of);

  /// Re-sends decided so far (join and mismatch).
  std::uint64_t resends() const { return resends_; }
  /// Returns decided so far.
  std::uint64_t returns() const { return returns_; }
  /// Mismatch-driven re-sends so far.
  std::uint64_t mismatchResends() const { return mismatch_resends_; }

 private:
  struct Peer {
    std::uint16_t incarnation = 0;
    double join_at_s = -1.0;          ///< < 0: no join action pending
    double mismatch_since_s = -1.0;   ///< < 0: views agree (or unknown)
    double interval_s = 0.0;
    double last_resend_s = -1e18;
    std::uint32_t reported_seq = 0;   ///< last seq of ours it reported merged
    double behind_since_s = -1.0;     ///< < 0: not behind our newest snapshot
  };
  struct Snapshot {
    std::uint32_t seq;
    StoreDigest components;
    StoreDigest contributions;
  };

  Config config_;
  std::uint16_t self_;
  std::uint16_t incarnation_;
  std::map<std::uint16_t, Peer> peers_;
  std::deque<Snapshot> snapshots_;
  std::uint64_t resends_ = 0;
  std::uint64_t returns_ = 0;
  std::uint64_t mismatch_resends_ = 0;
};

}  // namespace murmur::sharing
