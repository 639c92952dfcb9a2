#pragma once

#include <cstdint>
#include <map>

#include "robot_agent/sharing/team_sync.h"

namespace murmur::robot_agent {

/// The map digests teammates last reported in telemetry, and when (wall seconds) each was heard:
/// what a robot's drain compares its own digest with.
class PeerDigests {
 public:
  void record(const sharing::PeerReport& report, double now_s) {
    peers_[report.robot] = {report.store_count, report.store_digest, now_s};
  }
  /// Every teammate heard within `window_s` of `now_s` reports (count, digest).
  bool agree(std::uint64_t count, std::uint64_t digest, double window_s, double now_s) const {
    for (const auto& [robot, peer] : peers_)
      if (now_s - peer.heard_s <= window_s && (peer.count != count || peer.digest != digest)) return false;
    return true;
  }

 private:
  struct Peer {
    std::uint64_t count = 0;
    std::uint64_t digest = 0;
    double heard_s = -1e9;
  };
  std::map<std::uint16_t, Peer> peers_;
};

}  // namespace murmur::robot_agent
