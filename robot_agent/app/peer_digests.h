#pragma once

#include <cstdint>
#include <map>

#include "robot_agent/sharing/team_sync.h"

namespace murmur::robot_agent {

/// The map digests teammates reported in telemetry while they drained (state STOPPING): what a
/// robot's drain compares its own digest with. Only drain reports count: after the final tick no
/// robot creates components, so a drain report holds all its sender made, and when every
/// teammate's latest drain report equals this robot's digest, this robot holds the team's union.
/// A teammate not heard draining (silent, lost reports, dead) never agrees: the drain's timeout
/// bounds the wait.
class PeerDigests {
 public:
  /// `self` is this robot's id; teammates are 1..`team_robots` without it.
  PeerDigests(std::uint16_t self, int team_robots) : self_(self), team_robots_(team_robots) {}

  void record(const sharing::PeerReport& report) {
    if (!report.stopping || report.robot == self_) return;
    peers_[report.robot] = {report.store_count, report.store_digest};
  }
  /// Every teammate's latest drain report is (count, digest).
  bool agree(std::uint64_t count, std::uint64_t digest) const {
    for (int robot = 1; robot <= team_robots_; ++robot) {
      if (robot == self_) continue;
      const auto it = peers_.find(static_cast<std::uint16_t>(robot));
      if (it == peers_.end() || it->second.count != count || it->second.digest != digest) return false;
    }
    return true;
  }

 private:
  struct Peer {
    std::uint64_t count = 0;
    std::uint64_t digest = 0;
  };
  std::uint16_t self_;
  int team_robots_;
  std::map<std::uint16_t, Peer> peers_;
};

}  // namespace murmur::robot_agent
