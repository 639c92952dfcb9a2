#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

#include "monitor/app/live_history.h"
#include "monitor/team/team_map_view.h"

namespace murmur::monitor::testing {

/// A dashboard state as MonitorApp publishes it, for two robots over 10 simulated seconds.
inline nlohmann::json syntheticState(const TeamMapView& map) {
  LiveHistory history;
  nlohmann::json entropy_series = nlohmann::json::array(), coverage_series = nlohmann::json::array();
  for (int i = 0; i <= 10; ++i) {
    LivePoint p;
    p.sim_s = i;
    p.payload_bytes_per_s[1]["map_delta"] = 1500.0;  // components + supports
    p.payload_bytes_per_s[1]["components"] = 1200.0;
    p.payload_bytes_per_s[1]["supports"] = 300.0;
    p.payload_bytes_per_s[1]["telemetry"] = 200.0;
    p.payload_bytes_per_s[2]["map_delta"] = 900.0;
    p.payload_bytes_per_s[2]["components"] = 900.0;
    p.payload_bytes = 2600.0 * i;
    p.wire_bytes = 3400.0 * i;
    p.novel_points_bytes = 40000.0 * i;
    p.raw_depth_bytes = 800000.0 * i;
    history.add(p);
    entropy_series.push_back({i, 5000.0 * i});
    coverage_series.push_back({i, 0.042 * i});
  }
  nlohmann::json robots = nlohmann::json::array();
  for (int r : {1, 2}) {
    nlohmann::json trail = nlohmann::json::array();
    for (int i = 0; i <= 10; ++i) trail.push_back({-10.0 + i * r, -5.0 + 0.5 * i});
    robots.push_back({{"robot", r}, {"state", "exploring"}, {"p_W", {-10.0 + 10 * r, 0.0, 1.0}}, {"yaw_rad", 0.3},
                      {"components", 400 * r}, {"views", 5}, {"trail", trail},
                      {"payload_bytes_per_s", {{"map_delta", 1500.0}, {"components", 1200.0}, {"supports", 300.0}, {"view_delta", 0.0},
                                               {"telemetry", 200.0}, {"point_delta", 0.0}}},
                      {"payload_bytes", {{"map_delta", 15000}, {"components", 12000}, {"supports", 3000}, {"view_delta", 0},
                                         {"telemetry", 2000}, {"point_delta", 0}}},
                      {"wire_bytes_per_s", 1700.0}, {"wire_bytes", 17000}, {"novel_points_bytes", 200000}, {"raw_depth_bytes", 4000000}});
  }
  return {{"schema_version", 1}, {"scenario", "synthetic"}, {"config_name", "test"}, {"wall_s", 5.0}, {"sim_s", 10.0},
          {"duration_s", 20.0}, {"final", false},
          {"world_box", {{"min_W", {-20.0, -15.0, 0.0}}, {"max_W", {20.0, 15.0, 8.0}}}},
          {"entropy", {{"box_bits", 1.0e6}, {"reduction_bits", 50000.0}, {"fraction_of_box", 0.05}, {"series", entropy_series}}},
          {"coverage", {{"computing", false}, {"reachable_m3", 1234.5}, {"observed_m3", 518.49}, {"reachable_fraction", 0.42},
                        {"series", coverage_series}}},
          {"robots", robots}, {"history", history.json()}, {"views", map.viewsJson()},
          {"components_total", map.ellipseCount()}, {"ellipses_total", map.ellipseCount()}, {"wire_measured", true},
          {"frames_evaluated", 200}, {"frames_dropped", 0}};
}

/// A map with `n` ellipses along a line and three views.
inline TeamMapView syntheticMap(int n) {
  TeamMapView map;
  for (int i = 0; i < n; ++i) {
    MapEllipse e;
    e.id = static_cast<std::uint64_t>(i + 1);
    e.robot = i < n / 2 ? 1 : 2;  // two halves of the line: each owner's colour shows
    e.mean_W = Eigen::Vector3d(-18.0 + 36.0 * i / n, 10.0 * std::sin(0.05 * i), 1.0);
    e.cov_W = Eigen::Vector3d(0.04, 0.01, 0.01).asDiagonal();
    map.addComponent(e);
  }
  for (int v = 0; v < 3; ++v) map.upsertView({static_cast<std::uint64_t>(100 + v), 1, Eigen::Vector3d(5.0 * v, 3.0, 1.5), 0.5 * v, 10.0});
  return map;
}

}  // namespace murmur::monitor::testing
