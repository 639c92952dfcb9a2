#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace murmur::monitor {

/// A robot's telemetry as plain values (converted from idl/telemetry.idl by monitor/dds).
/// Counters are cumulative since the robot's start; bytes are CDR payload bytes.
struct RobotStatus {
  int robot = 0;
  int incarnation = 0;
  std::uint32_t tick = 0;
  double stamp_s = 0.0;          ///< simulated time of the telemetry, seconds
  std::string state;             ///< "starting", "exploring", "done", "stopping", "finished"
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< estimated position, metres, frame W
  double yaw_rad = 0.0;
  std::uint32_t components = 0;  ///< in the robot's global GMM (all robots)
  std::uint32_t own_components = 0;
  std::uint32_t views = 0;
  double local_entropy_bits = 0.0;
  double mapping_ms = 0.0;       ///< last frame's mapping time
  double planning_ms = 0.0;
  std::uint64_t frames = 0;
  std::uint64_t points_in = 0;
  std::uint64_t points_novel = 0;
  std::uint64_t components_created = 0;
  std::uint64_t map_delta_bytes = 0;
  std::uint64_t view_delta_bytes = 0;
  std::uint64_t telemetry_bytes = 0;
  std::uint64_t novel_points_bytes = 0;  ///< counterfactual: its novel points (baseline E2)
  std::uint64_t raw_depth_bytes = 0;     ///< counterfactual: its raw depth images
  std::uint32_t rejected_messages = 0;
  std::uint32_t collisions = 0;
};

/// JSON object of a status, keys as the field names ("p_W" as [x, y, z]).
void to_json(nlohmann::json& j, const RobotStatus& s);

/// Per-robot telemetry over time: the latest status, a position trail and the rows of
/// robots.csv. Pure: statuses are passed in as received. Not thread-safe.
class RobotTracker {
 public:
  struct Config {
    std::size_t max_trail_points = 4000;  ///< oldest trail points are dropped beyond this
    double trail_min_step_m = 0.05;       ///< a new trail point only after moving this far
  };

  RobotTracker() = default;
  explicit RobotTracker(Config config) : config_(config) {}

  /// Records one status; an older tick of the same incarnation than the latest is ignored (false).
  bool update(const RobotStatus& status);
  /// The latest status per robot, by robot id.
  const std::map<int, RobotStatus>& latest() const { return latest_; }
  /// Positions the robot went through, oldest first (empty for an unknown robot).
  std::vector<Eigen::Vector3d> trail(int robot) const;
  /// Counterfactual rates of a robot over its run so far: cumulative bytes / its simulated time.
  double novelPointsBytesPerSimS(int robot) const;
  /// Raw depth counterpart of novelPointsBytesPerSimS().
  double rawDepthBytesPerSimS(int robot) const;
  /// robots.csv: header kCsvHeader and one row per status recorded.
  const std::string& csv() const { return csv_; }

  /// Header line of robots.csv (documented in docs/monitor.md).
  static const char* const kCsvHeader;

 private:
  Config config_;
  std::map<int, RobotStatus> latest_;
  std::map<int, std::deque<Eigen::Vector3d>> trails_;
  std::string csv_;
};

}  // namespace murmur::monitor
