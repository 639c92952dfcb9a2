#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace murmur::monitor {

/// Traffic kind of the components part of MapDeltas (docs/monitor.md, "Map deltas: components and supports").
inline constexpr const char* kComponentsKind = "components";
/// Traffic kind of the support-update part of MapDeltas.
inline constexpr const char* kSupportsKind = "supports";

/// Counters of one (robot, topic) stream.
struct StreamTotals {
  std::uint64_t samples = 0;
  std::uint64_t bytes = 0;  ///< CDR payload bytes
};

/// Rates of one stream over the sliding window.
struct StreamRates {
  double samples_per_s = 0.0;
  double bytes_per_s = 0.0;
};

/// One row of the traffic table.
struct TrafficRow {
  int robot;
  std::string topic;
  StreamTotals totals;
  StreamRates rates;
};

/// Counts samples and bytes per (robot, topic), cumulative and as rates over a sliding
/// window. Pure: times (seconds, any monotonic origin) are passed in. Not thread-safe.
class TrafficMeter {
 public:
  struct Config {
    double window_s = 5.0;  ///< length of the sliding window for rates
  };

  explicit TrafficMeter(Config config) : config_(config) {}

  /// Records one received sample.
  void record(int robot, const std::string& topic, std::uint32_t bytes, double now_s);
  /// All streams seen, ordered by robot then topic, with rates as of `now_s`.
  std::vector<TrafficRow> rows(double now_s);
  /// Per-topic sums over robots (robot = 0 in the rows).
  std::vector<TrafficRow> totalsByTopic(double now_s);
  /// Cumulative totals of one stream (zeros if never seen).
  StreamTotals totals(int robot, const std::string& topic) const;

 private:
  struct Stream {
    StreamTotals totals;
    std::deque<std::pair<double, std::uint32_t>> window;  ///< (time, bytes) inside the window
  };
  StreamRates rates(Stream& stream, double now_s);

  Config config_;
  std::map<std::pair<int, std::string>, Stream> streams_;
};

/// True for the kinds that split a MapDelta (their bytes are also in its "map_delta" row).
bool isMapDeltaPart(const std::string& kind);
/// A plain-text table of the rows (one line per stream, a total line at the end, which
/// counts a MapDelta once: without its components and supports rows).
std::string formatTrafficTable(const std::vector<TrafficRow>& rows, double sim_s);

}  // namespace murmur::monitor
