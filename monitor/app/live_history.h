#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace murmur::monitor {

/// One moment of the dashboard's time series.
struct LivePoint {
  double sim_s = 0.0;
  std::map<int, std::map<std::string, double>> payload_bytes_per_s;  ///< per robot, per kind
  double payload_bytes = 0.0;       ///< team cumulative
  double wire_bytes = -1.0;         ///< team cumulative RTPS bytes; < 0: not measured
  double novel_points_bytes = 0.0;  ///< team cumulative counterfactual
  double raw_depth_bytes = 0.0;     ///< team cumulative counterfactual
};

/// The dashboard's time series, bounded: when full, every second point is dropped (the whole
/// run stays visible at a coarser step). Pure; not thread-safe.
class LiveHistory {
 public:
  struct Config {
    std::size_t max_points = 1200;
  };

  LiveHistory() = default;
  explicit LiveHistory(Config config) : config_(config) {}

  /// Appends a point (sim_s should not decrease).
  void add(LivePoint point);
  /// Number of points kept.
  std::size_t size() const { return points_.size(); }
  /// {"sim_s": [...], "payload_bytes_per_s": {"<robot>": {"<kind>": [...]}}, "cumulative":
  /// {"payload_bytes", "wire_bytes", "novel_points_bytes", "raw_depth_bytes": [...]}}; values a
  /// point does not have are null.
  nlohmann::json json() const;

 private:
  Config config_;
  std::vector<LivePoint> points_;
};

}  // namespace murmur::monitor
