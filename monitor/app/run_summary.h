#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "monitor/evaluation/coverage_metrics.h"
#include "monitor/evaluation/exploration_metrics.h"
#include "monitor/team/robot_tracker.h"
#include "monitor/traffic/traffic_meter.h"
#include "monitor/traffic/wire_meter.h"

namespace murmur::monitor {

/// Everything the run summary is made of (gathered by MonitorApp at the end of a run).
struct RunSummaryInputs {
  std::string scenario;                 ///< the scenario's `name` (it names the run folder)
  std::string config_name;              ///< monitor.config_name, else the scenario's name
  int robots = 0;                       ///< team.robots
  double simulated_s = 0.0;             ///< last simulated time seen on the clock
  double wall_s = 0.0;                  ///< monitor's wall time from start to end
  std::optional<ExplorationSummary> exploration;  ///< empty when evaluation is off
  double box_bits = 0.0;                ///< entropy of the all-unknown evaluation box
  std::optional<CoverageSummary> coverage;  ///< empty when evaluation or coverage is off, or the reachable set was not computed
  std::map<int, std::map<std::string, StreamTotals>> payload;  ///< per robot, per kind (topic label)
  bool wire_measured = false;           ///< RTPS_SENT statistics were received
  std::map<int, WireTotals> wire;       ///< per robot
  std::map<int, nlohmann::json> wire_by_kind;  ///< per robot: cumulative wire bytes per kind, "statistics", "protocol", "total"
  std::string wire_method = "apportioned";     ///< how wire_by_kind was made (docs/monitor.md)
  std::map<int, RobotStatus> last_status;  ///< last telemetry of each robot
  std::size_t components_overheard = 0; ///< distinct components in the MapDeltas heard
  std::size_t views_known = 0;          ///< views in the union of the libraries heard
  std::uint64_t frames_evaluated = 0;
  std::uint64_t frames_dropped = 0;
  std::uint64_t frames_skipped = 0;     ///< not evaluated by design (monitor.evaluation_frame_stride)
  double cpu_s = -1.0;                  ///< the monitor's own CPU time (user + system); < 0: unknown
};

/// The "summary" object of monitor.json (schema: docs/monitor.md, monitor/app/summary_schema.json).
/// Rates are bytes per simulated second over the whole run. Pure.
nlohmann::json buildRunSummary(const RunSummaryInputs& in);

}  // namespace murmur::monitor
