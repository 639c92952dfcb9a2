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
  std::uint32_t port = 0;       ///< the locator's port (0: unknown)
  std::uint32_t payload_bytes = 0;  ///< CDR size of this statistics sample itself (its own cost on the wire)
};

/// Wire totals of one robot.
struct WireTotals {
  std::uint64_t packets = 0;
  std::uint64_t bytes = 0;      ///< RTPS bytes, every destination summed (what its radio transmits)
  double bytes_per_s = 0.0;     ///< over the sliding window
  int destinations = 0;         ///< distinct destination locators that received bytes
  std::uint64_t statistics_samples = 0;  ///< RTPS_SENT reports its participants published
  std::uint64_t statistics_bytes = 0;    ///< their CDR payload bytes
  double statistics_bytes_per_s = 0.0;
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
  struct Counts {
    std::uint64_t packets = 0;
    std::uint64_t bytes = 0;
  };
  struct Point {
    double time_s;
    std::uint64_t bytes, statistics_bytes;
  };
  struct Participant {
    std::map<std::string, Counts> per_locator;
    std::uint64_t statistics_samples = 0, statistics_bytes = 0;
    std::deque<Point> history;  ///< totals inside the window
    std::uint64_t packets() const;
    std::uint64_t bytes() const;
    int destinations() const;
  };

  Config config_;
  std::map<ParticipantPrefix, int> robot_of_;
  std::map<ParticipantPrefix, Participant> participants_;
};

}  // namespace murmur::monitor
