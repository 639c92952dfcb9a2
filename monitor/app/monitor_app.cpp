#include "monitor/app/monitor_app.h"

#include <chrono>
#include <cstdio>
#include <iostream>

#include "common/cli/process_options.h"
#include "common/dds/topics.h"
#include "common/util/shutdown.h"

namespace murmur::monitor {
namespace {

double wallNow() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

MonitorApp::MonitorApp(MonitorConfig config, std::string run_dir, std::shared_ptr<spdlog::logger> log)
    : config_(std::move(config)),
      run_dir_(std::move(run_dir)),
      log_(std::move(log)),
      bus_(config_.dds),
      meter_(TrafficMeter::Config{config_.monitor.window_s}) {
  csv_ = "wall_s,sim_s,robot,topic,samples,payload_bytes,samples_per_s,payload_bytes_per_s\n";
}

void MonitorApp::poll(double now_s) {
  for (const TeamSample& s : bus_.drainTeam()) meter_.record(s.robot, dds::topicLabel(s.topic), s.bytes, now_s);
  for (const msg::Telemetry& t : bus_.drainTelemetry())
    last_telemetry_[t.robot()] = {{"tick", t.tick()},
                                  {"incarnation", t.incarnation()},
                                  {"stamp_ns", t.stamp_ns()},
                                  {"position", {t.x_m(), t.y_m(), t.z_m()}},
                                  {"components", t.components()},
                                  {"own_components", t.own_components()},
                                  {"views", t.views()},
                                  {"map_digest", t.map_digest()},
                                  {"frames", t.frames()},
                                  {"points_in", t.points_in()},
                                  {"points_novel", t.points_novel()},
                                  {"components_created", t.components_created()},
                                  {"map_delta_bytes", t.map_delta_bytes()},
                                  {"view_delta_bytes", t.view_delta_bytes()},
                                  {"novel_points_bytes", t.novel_points_bytes()},
                                  {"raw_depth_bytes", t.raw_depth_bytes()},
                                  {"rejected_messages", t.rejected_messages()},
                                  {"mapping_ms", t.mapping_ms()},
                                  {"planning_ms", t.planning_ms()},
                                  {"local_entropy_bits", t.local_entropy_bits()}};
  if (auto clock = bus_.latestClock()) {
    last_tick_ = clock->tick;
    sim_s_ = static_cast<double>(clock->stamp_ns) * 1e-9;
    final_seen_ = final_seen_ || clock->final_tick;
  }
}

void MonitorApp::report(double now_s) {
  const std::vector<TrafficRow> rows = meter_.rows(now_s);
  std::cout << formatTrafficTable(rows, sim_s_) << std::flush;
  char line[200];
  for (const TrafficRow& r : rows) {
    std::snprintf(line, sizeof line, "%.3f,%.3f,%d,%s,%llu,%llu,%.3f,%.1f\n", now_s - start_s_, sim_s_, r.robot, r.topic.c_str(),
                  static_cast<unsigned long long>(r.totals.samples), static_cast<unsigned long long>(r.totals.bytes),
                  r.rates.samples_per_s, r.rates.bytes_per_s);
    csv_ += line;
  }
}

void MonitorApp::run() {
  start_s_ = wallNow();
  double last_report = start_s_;
  double final_at = 0.0;
  log_->info("listening on SIM domain {} and TEAM domain {}", config_.dds.sim_domain, config_.dds.team_domain);
  while (!util::Shutdown::requested()) {
    util::Shutdown::sleepFor(std::chrono::milliseconds(50));
    const double now = wallNow();
    poll(now);
    if (final_seen_ && final_at == 0.0) final_at = now;
    if (now - last_report >= config_.monitor.print_period_s) {
      report(now);
      last_report = now;
    }
    if (final_at > 0.0 && now - final_at >= config_.monitor.drain_after_final_s) break;
  }
  const double now = wallNow();
  poll(now);
  if (now - last_report > 0.2 * config_.monitor.print_period_s) report(now);
  if (!run_dir_.empty()) writeCsv();
}

void MonitorApp::writeCsv() const { cli::writeFileAtomically(run_dir_ + "/traffic.csv", csv_); }

nlohmann::json MonitorApp::summary() {
  nlohmann::json robots = nlohmann::json::object();
  for (const TrafficRow& r : meter_.rows(wallNow())) {
    robots[std::to_string(r.robot)]["topics"][r.topic] = {{"samples", r.totals.samples}, {"payload_bytes", r.totals.bytes}};
  }
  for (const auto& [robot, t] : last_telemetry_) robots[std::to_string(robot)]["last_telemetry"] = t;
  nlohmann::json topics = nlohmann::json::object();
  for (const TrafficRow& r : meter_.totalsByTopic(wallNow()))
    topics[r.topic] = {{"samples", r.totals.samples}, {"payload_bytes", r.totals.bytes}};
  return {{"last_tick", last_tick_}, {"final_tick_seen", final_seen_}, {"simulated_s", sim_s_},
          {"wall_s", wallNow() - start_s_}, {"robots", robots}, {"topics", topics}};
}

}  // namespace murmur::monitor
