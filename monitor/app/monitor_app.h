#pragma once

#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <spdlog/logger.h>

#include "monitor/app/monitor_config.h"
#include "monitor/dds/monitor_bus.h"
#include "monitor/evaluation/evaluation_grid.h"
#include "monitor/evaluation/exploration_metrics.h"
#include "monitor/traffic/traffic_meter.h"

namespace murmur::monitor {

/// The ground station: listens to the team, prints a live traffic table once a second and
/// writes traffic.csv and monitor.json into the run folder. Never publishes.
class MonitorApp {
 public:
  MonitorApp(MonitorConfig config, std::string run_dir, std::shared_ptr<spdlog::logger> log);

  /// Runs until the final tick has been seen (plus a short drain) or a stop request.
  void run();
  /// Totals per robot and topic, and the last telemetry of each robot.
  nlohmann::json summary();

 private:
  void poll(double now_s);
  void report(double now_s);
  void writeOutputs() const;
  void evaluate(std::vector<FrameSample> frames);

  MonitorConfig config_;
  std::string run_dir_;
  std::shared_ptr<spdlog::logger> log_;
  MonitorBus bus_;
  TrafficMeter meter_;
  double start_s_ = 0.0;
  double sim_s_ = 0.0;
  std::uint32_t last_tick_ = 0;
  bool final_seen_ = false;
  std::string csv_;
  std::map<int, nlohmann::json> last_telemetry_;
  std::unique_ptr<EvaluationGrid> grid_;   ///< null when evaluation is off
  ExplorationMetrics metrics_;
  std::uint64_t frames_evaluated_ = 0;
};

}  // namespace murmur::monitor
