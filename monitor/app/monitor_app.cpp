#include "monitor/app/monitor_app.h"

#include <chrono>
#include <cstdio>
#include <algorithm>
#include <iostream>

#include "common/cli/process_options.h"
#include "common/dds/topics.h"
#include "common/util/shutdown.h"
#include "common/util/steady_clock.h"
#include "monitor/evaluation/grid_file.h"
#include "world_sim/scene/world_config.h"

namespace murmur::monitor {
MonitorApp::MonitorApp(MonitorConfig config, std::string run_dir, std::shared_ptr<spdlog::logger> log)
    : config_(std::move(config)),
      run_dir_(std::move(run_dir)),
      log_(std::move(log)),
      bus_(config_.dds, config_.monitor.evaluate ? config_.common.team.robots : 0),
      meter_(TrafficMeter::Config{config_.monitor.window_s}),
      metrics_(config_.monitor.metrics) {
  csv_ = "wall_s,sim_s,robot,topic,samples,payload_bytes,samples_per_s,payload_bytes_per_s\n";
  if (config_.monitor.evaluate) {
    const scene::World world = scene::loadWorld(config_.world);
    grid_ = std::make_unique<EvaluationGrid>(world.bounds_W, config_.monitor.evaluation);
    log_->info("evaluation grid over the world's {:.1f} x {:.1f} x {:.1f} m box at {:.2f} m: {} cells",
               world.bounds_W.sizes().x(), world.bounds_W.sizes().y(), world.bounds_W.sizes().z(),
               config_.monitor.evaluation.resolution_m, static_cast<long long>(grid_->initialEntropyBits()));
  }
}

void MonitorApp::evaluate(std::vector<FrameSample> frames) {
  if (!grid_ || frames.empty()) return;
  double latest_s = 0.0;
  for (const FrameSample& f : frames) {
    DepthFrameView view;
    view.width = f.width;
    view.height = f.height;
    view.fx = f.fx;
    view.fy = f.fy;
    view.cx = f.cx;
    view.cy = f.cy;
    view.max_range_m = f.max_range_m;
    view.depth_mm = f.depth_mm;
    view.T_W_C = f.T_W_C;
    grid_->integrate(view);
    ++frames_evaluated_;
    latest_s = std::max(latest_s, static_cast<double>(f.stamp_ns) * 1e-9);
  }
  metrics_.add(latest_s, grid_->entropyBits(), grid_->entropyReductionBits());
}

void MonitorApp::poll(double now_s) {
  evaluate(bus_.drainFrames());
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
  std::cout << formatTrafficTable(rows, sim_s_);
  if (grid_) {
    char line[160];
    std::snprintf(line, sizeof line, "%14s | entropy reduction %.0f bits of %.0f (%.2f %%), %llu frames evaluated\n", "",
                  grid_->entropyReductionBits(), grid_->initialEntropyBits(),
                  100.0 * grid_->entropyReductionBits() / std::max(1.0, grid_->initialEntropyBits()),
                  static_cast<unsigned long long>(frames_evaluated_));
    std::cout << line;
  }
  std::cout << std::flush;
  char line[200];
  for (const TrafficRow& r : rows) {
    std::snprintf(line, sizeof line, "%.3f,%.3f,%d,%s,%llu,%llu,%.3f,%.1f\n", now_s - start_s_, sim_s_, r.robot, r.topic.c_str(),
                  static_cast<unsigned long long>(r.totals.samples), static_cast<unsigned long long>(r.totals.bytes),
                  r.rates.samples_per_s, r.rates.bytes_per_s);
    csv_ += line;
  }
}

void MonitorApp::run() {
  start_s_ = util::steadySeconds();
  double last_report = start_s_;
  double final_at = 0.0;
  log_->info("listening on SIM domain {} and TEAM domain {}", config_.dds.sim_domain, config_.dds.team_domain);
  while (!util::Shutdown::requested()) {
    util::Shutdown::sleepFor(std::chrono::milliseconds(50));
    const double now = util::steadySeconds();
    poll(now);
    if (final_seen_ && final_at == 0.0) final_at = now;
    if (now - last_report >= config_.monitor.print_period_s) {
      report(now);
      last_report = now;
    }
    if (final_at > 0.0 && now - final_at >= config_.monitor.drain_after_final_s) break;
  }
  const double now = util::steadySeconds();
  poll(now);
  if (now - last_report > 0.2 * config_.monitor.print_period_s) report(now);
  if (!run_dir_.empty()) writeOutputs();
}

void MonitorApp::writeOutputs() const {
  cli::writeFileAtomically(run_dir_ + "/traffic.csv", csv_);
  if (!grid_) return;
  cli::writeFileAtomically(run_dir_ + "/entropy.csv", metrics_.csv());
  if (writeGridBt(*grid_, run_dir_ + "/evaluation_grid.bt") != GridFileStatus::kOk)
    log_->error("could not write {}/evaluation_grid.bt", run_dir_);
}

nlohmann::json MonitorApp::summary() {
  nlohmann::json robots = nlohmann::json::object();
  for (const TrafficRow& r : meter_.rows(util::steadySeconds())) {
    robots[std::to_string(r.robot)]["topics"][r.topic] = {{"samples", r.totals.samples}, {"payload_bytes", r.totals.bytes}};
  }
  for (const auto& [robot, t] : last_telemetry_) robots[std::to_string(robot)]["last_telemetry"] = t;
  nlohmann::json topics = nlohmann::json::object();
  for (const TrafficRow& r : meter_.totalsByTopic(util::steadySeconds()))
    topics[r.topic] = {{"samples", r.totals.samples}, {"payload_bytes", r.totals.bytes}};
  nlohmann::json out = {{"last_tick", last_tick_}, {"final_tick_seen", final_seen_}, {"simulated_s", sim_s_},
                        {"wall_s", util::steadySeconds() - start_s_}, {"robots", robots}, {"topics", topics}};
  if (grid_) {
    out["exploration"] = metrics_.summary();
    out["exploration"]["frames_evaluated"] = frames_evaluated_;
    out["exploration"]["box_cells"] = grid_->initialEntropyBits();
  }
  return out;
}

}  // namespace murmur::monitor
