#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>

namespace murmur::monitor {

/// A DDS participant's GUID prefix (12 bytes): all its writers share it.
using ParticipantPrefix = std::array<std::uint8_t, 12>;

/// One RTPS_SENT statistics report: what a participant has sent to one locator so far.
struct WireSample {
  ParticipantPrefix participant{};
  std::string locator;          ///< destination, e.g. "UDPv4:127.0.0.1:7411"
  std::uint64_t packets = 0;    ///< cumulative RTPS datagrams
  std::uint64_t bytes = 0;      ///< cumulative RTPS datagram bytes (UDP payload)
};

/// Wire totals of one robot.
struct WireTotals {
  std::uint64_t packets = 0;
  std::uint64_t bytes = 0;      ///< RTPS bytes, every destination summed (what its radio transmits)
  double bytes_per_s = 0.0;     ///< over the sliding window
};

/// On-the-wire bytes per robot from Fast DDS's RTPS_SENT statistics: cumulative counters per
/// (participant, destination locator), attributed to robots through the participant GUID prefix
/// of the samples each robot writes. Pure: times are passed in. Not thread-safe.
class WireMeter {
 public:
  struct Config {
    double window_s = 5.0;  ///< sliding window of the rates
  };

  WireMeter() = default;
  explicit WireMeter(Config config) : config_(config) {}

  /// Attributes a participant to a robot (learned from a sample the robot wrote).
  void learnParticipant(const ParticipantPrefix& participant, int robot);
  /// Records one statistics report (counters only grow; an older, smaller report is ignored).
  void record(const WireSample& sample, double now_s);
  /// Totals per robot over every participant attributed to it, as of `now_s`.
  std::map<int, WireTotals> perRobot(double now_s);
  /// Bytes reported by participants no robot has been attributed to (e.g. the monitor itself).
  std::uint64_t unattributedBytes() const;

 private:
  struct Participant {
    std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> per_locator;  ///< (packets, bytes)
    std::deque<std::pair<double, std::uint64_t>> history;  ///< (time, total bytes) inside the window
    std::uint64_t packets() const;
    std::uint64_t bytes() const;
  };

  Config config_;
  std::map<ParticipantPrefix, int> robot_of_;
  std::map<ParticipantPrefix, Participant> participants_;
};

}  // namespace murmur::monitor
