#include "monitor/app/monitor_app.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "common/cli/process_options.h"
#include "common/util/shutdown.h"
#include "common/util/steady_clock.h"
#include "monitor/evaluation/grid_file.h"
#include "monitor/evaluation/top_down_view.h"
#include "world_sim/scene/world_config.h"

namespace murmur::monitor {

namespace {

nlohmann::json telemetryJson(const msg::Telemetry& t) {
  return {{"tick", t.tick()},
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
}

}  // namespace

double processCpuSeconds() {
  rusage usage{};
  if (::getrusage(RUSAGE_SELF, &usage) != 0) return -1.0;
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

MonitorApp::MonitorApp(MonitorConfig config, std::string run_dir, std::shared_ptr<spdlog::logger> log)
    : config_(std::move(config)),
      run_dir_(std::move(run_dir)),
      log_(std::move(log)),
      bus_(config_.dds, config_.monitor.evaluate ? config_.common.team.robots : 0,
           static_cast<std::size_t>(config_.monitor.frame_queue_depth), config_.monitor.wire_statistics),
      meter_(TrafficMeter::Config{config_.monitor.window_s}),
      wire_(WireMeter::Config{config_.monitor.window_s}),
      apportioner_(config_.monitor.wire_apportion),
      terminal_(STDOUT_FILENO, config_.monitor.terminal),
      dashboard_(config_.monitor.dashboard),
      metrics_(config_.monitor.metrics),
      coverage_(config_.monitor.coverage) {
  csv_ = "wall_s,sim_s,robot,topic,samples,payload_bytes,samples_per_s,payload_bytes_per_s,wire_bytes,wire_bytes_per_s\n";
  scene::World world = scene::loadWorld(config_.world);
  bounds_W_ = world.bounds_W;
  if (config_.monitor.evaluate) {
    grid_ = std::make_unique<EvaluationGrid>(world.bounds_W, config_.monitor.evaluation);
    FrameBacklog::Config backlog;
    backlog.capacity = static_cast<std::size_t>(config_.monitor.frame_queue_depth) *
                       static_cast<std::size_t>(std::max(1, config_.common.team.robots));
    backlog.frame_stride = config_.monitor.evaluation_frame_stride;
    coverage_on_ = config_.monitor.coverage.enabled;
    backlog_ = std::make_unique<FrameBacklog>(*grid_, metrics_, backlog, coverage_on_ ? &coverage_ : nullptr);
    log_->info("evaluation grid over the world's {:.1f} x {:.1f} x {:.1f} m box at {:.2f} m: {} cells",
               world.bounds_W.sizes().x(), world.bounds_W.sizes().y(), world.bounds_W.sizes().z(),
               config_.monitor.evaluation.resolution_m, static_cast<long long>(grid_->initialEntropyBits()));
  }
  if (!run_dir_.empty() && config_.monitor.recording.enabled) startRecording();
  if (coverage_on_) {
    const PlanningFenceKeys& fence = config_.planning;
    coverage_region_W_ = fence.hasGeofence() ? Eigen::AlignedBox3d(fence.geofence_min_m, fence.geofence_max_m) : world.bounds_W;
    mesh_W_ = std::move(world.mesh);
    log_->info("coverage of the reachable volume: body radius {:.2f} m (sim.collision.radius_m), inside {}; computed once the "
               "first frame of each of the {} robots has given its position",
               config_.sim.collision.radius_m, fence.hasGeofence() ? "the geofence" : "the world's box", config_.common.team.robots);
  }
}

void MonitorApp::startRecording() {
  const std::string path = run_dir_ + "/run.mcap";
  mcap_file_.open(path, std::ios::binary | std::ios::trunc);
  if (!mcap_file_) {
    log_->error("cannot write {}: the run is not recorded", path);
    return;
  }
  recorder_ = std::make_unique<RunRecorder>(config_.monitor.recording, mcap_file_);
  bus_.keepCdr([this](dds::Topic topic) { return recorder_ && recorder_->records(topic); });
  log_->info("recording what the monitor overhears to {} (MCAP, at most {:.0f} MB)", path, config_.monitor.recording.max_mb);
}

void MonitorApp::finishRecording() {
  if (!recorder_) return;
  recorder_->finish();
  mcap_file_.close();
  log_->info("run.mcap: {} messages, {:.1f} MB, {} samples left out past max_mb", recorder_->messages(),
             static_cast<double>(recorder_->bytes()) / 1e6, recorder_->overBudget());
}

void MonitorApp::startReachableWhenSeeded() {
  if (!coverage_on_ || reachable_job_ || coverage_.ready() || first_p_W_.empty()) return;
  // All robots' starts, or (a robot never sent a frame) whatever is known at the final tick.
  if (static_cast<int>(first_p_W_.size()) < config_.common.team.robots && !final_seen_) return;
  std::vector<Eigen::Vector3d> seeds;
  for (const auto& [robot, p_W] : first_p_W_) seeds.push_back(p_W);
  reachable_job_ = std::make_unique<ReachableJob>(std::move(mesh_W_), grid_->lattice(), coverage_region_W_, std::move(seeds),
                                                  ReachableVolume::Config{config_.sim.collision.radius_m});
  mesh_W_ = {};
  log_->info("computing the reachable volume from {} robots' start positions (in the background)", first_p_W_.size());
}

void MonitorApp::collectReachable(double wait_s) {
  if (!reachable_job_) return;
  std::optional<ReachableResult> result = reachable_job_->take(wait_s);
  if (!result) return;
  reachable_job_.reset();
  if (!result->volume) {
    log_->warn("the reachable volume was not computed ({}): no coverage", result->error.empty() ? "stopped" : result->error);
    return;
  }
  const ReachableStats& s = result->volume->stats();
  log_->info("reachable volume: {:.1f} m3 ({} cells of {:.2f} m) in {:.2f} s; {} blocks kept, peak {:.1f} MB; {} frames' cells counted",
             result->volume->volume_m3(), result->volume->cellCount(), config_.monitor.evaluation.resolution_m, result->wall_s,
             s.blocks_reachable, 1e-6 * static_cast<double>(s.peak_bytes), framesEvaluated());
  if (s.seeds_rejected > 0)
    log_->warn("{} of {} robots' start positions have no free cell next to them (closer than {:.2f} m to the world): left out",
               s.seeds_rejected, s.seeds_rejected + s.seeds_used, config_.sim.collision.radius_m);
  coverage_.setReachable(std::move(*result->volume));
}

void MonitorApp::evaluatePending(double budget_s) {
  if (!backlog_) return;
  const double until = util::steadySeconds() + budget_s;
  backlog_->evaluate([&] { return util::steadySeconds() < until; });
}

void MonitorApp::poll() {
  if (auto clock = bus_.latestClock()) {
    last_tick_ = clock->tick;
    sim_s_ = static_cast<double>(clock->stamp_ns) * 1e-9;
    final_seen_ = final_seen_ || clock->final_tick;
  }
  for (FrameSample& f : bus_.drainFrames()) {
    if (coverage_on_ && !first_p_W_.count(f.robot)) first_p_W_[f.robot] = f.T_W_B.translation();
    if (backlog_) backlog_->push(std::move(f));
  }
  startReachableWhenSeeded();
  // Rates are per simulated second (the robots' time), as in the paper's Fig. 7.
  for (const TeamSample& s : bus_.drainTeam()) {
    for (const auto& [kind, bytes] : trafficKindsOf(s)) meter_.record(s.robot, kind, bytes, sim_s_);
    wire_.learnParticipant(s.participant, s.robot);
    if (recorder_ && !s.cdr.empty()) recorder_->teamSample(s.topic, sim_s_, s.cdr);
  }
  for (const WireSample& w : bus_.drainWire()) {
    wire_.record(w, sim_s_);
    wire_seen_ = true;
  }
  const std::vector<MapEllipse> ellipses = bus_.drainEllipses();
  for (const MapEllipse& e : ellipses) {
    ++components_overheard_;
    team_map_.addComponent(e);
  }
  if (recorder_ && !ellipses.empty()) recorder_->mapComponents(sim_s_, ellipses);
  for (const ViewChanges& changes : bus_.drainViewChanges()) {
    for (const ViewMarker& v : changes.upsert) team_map_.upsertView(v);
    for (std::uint64_t id : changes.removed) team_map_.removeView(id);
  }
  for (const msg::Telemetry& t : bus_.drainTelemetry()) {
    last_telemetry_[t.robot()] = telemetryJson(t);
    if (recorder_) recorder_->pose(t.robot(), static_cast<double>(t.stamp_ns()) * 1e-9, {t.x_m(), t.y_m(), t.z_m()}, t.yaw_rad());
    robots_.update(statusOf(t));
  }
}

void MonitorApp::report(double now_s) {
  terminal_.show(liveView());
  const std::map<int, RobotWire> wire = wireByKind();
  char line[256];
  auto wireColumns = [&](int robot, const std::string& kind) -> std::string {
    auto w = wire.find(robot);
    if (w == wire.end()) return "n/a,n/a";
    char text[64];
    std::snprintf(text, sizeof text, "%.0f,%.1f", kindBytes(w->second.total, kind), kindBytes(w->second.rate, kind));
    return text;
  };
  for (const TrafficRow& r : meter_.rows(sim_s_)) {
    std::snprintf(line, sizeof line, "%.3f,%.3f,%d,%s,%llu,%llu,%.3f,%.1f,%s\n", now_s - start_s_, sim_s_, r.robot, r.topic.c_str(),
                  static_cast<unsigned long long>(r.totals.samples), static_cast<unsigned long long>(r.totals.bytes),
                  r.rates.samples_per_s, r.rates.bytes_per_s, wireColumns(r.robot, r.topic).c_str());
    csv_ += line;
  }
  // The statistics samples (their payload is known: a fixed-size type) and the protocol rest.
  for (const auto& [robot, w] : wire) {
    const auto stats = w.measured;
    std::snprintf(line, sizeof line, "%.3f,%.3f,%d,statistics,%llu,%llu,%.3f,%.1f,%s\n", now_s - start_s_, sim_s_, robot,
                  static_cast<unsigned long long>(stats.statistics_samples), static_cast<unsigned long long>(stats.statistics_bytes),
                  stats.statistics_samples > 0 ? stats.statistics_bytes_per_s * static_cast<double>(stats.statistics_samples) /
                                                     static_cast<double>(std::max<std::uint64_t>(1, stats.statistics_bytes))
                                               : 0.0,
                  stats.statistics_bytes_per_s, wireColumns(robot, "statistics").c_str());
    csv_ += line;
    std::snprintf(line, sizeof line, "%.3f,%.3f,%d,protocol,0,0,0.000,0.0,%s\n", now_s - start_s_, sim_s_, robot,
                  wireColumns(robot, "protocol").c_str());
    csv_ += line;
  }
  if (!wire_seen_) return;
  for (const auto& [robot, w] : wire) {
    std::snprintf(line, sizeof line, "%.3f,%.3f,%d,%llu,%llu,%.1f\n", now_s - start_s_, sim_s_, robot,
                  static_cast<unsigned long long>(w.measured.packets), static_cast<unsigned long long>(w.measured.bytes),
                  w.measured.bytes_per_s);
    wire_csv_ += line;
  }
}

void MonitorApp::publishDashboard(double now_s, bool final) {
  if (dashboard_.url().empty()) return;
  // The ellipses and the ellipsoids are the same components in the same order.
  const std::size_t drawn = team_map_.ellipseCount();
  dashboard_.appendEllipses(team_map_.ellipsesJson(ellipses_published_, drawn)["ellipses"]);
  dashboard_.appendEllipsoids(team_map_.ellipsoidsJson(ellipses_published_, drawn)["ellipsoids"]);
  ellipses_published_ = drawn;
  dashboard_.setState(dashboardState(now_s));
  // The top-down view scans the whole evaluation grid: every kOccupancyPeriodS, and at the end.
  if (grid_ && (final || now_s - occupancy_published_s_ >= kOccupancyPeriodS)) {
    const TopDownView view = topDownView(*grid_);
    dashboard_.setOccupancy({{"width", view.width},
                             {"height", view.height},
                             {"pixel_m", view.pixel_m},
                             {"min_W", {view.min_W.x(), view.min_W.y()}},
                             {"cells", view.encoded()}});
    occupancy_published_s_ = now_s;
  }
}

bool MonitorApp::allRobotsFinished() const {
  for (const auto& [robot, status] : robots_.latest())
    if (status.state != "finished") return false;
  return true;
}

void MonitorApp::run() {
  start_s_ = util::steadySeconds();
  if (config_.monitor.dashboard.port != 0) {
    std::string error;
    if (dashboard_.start(error)) {
      log_->info("dashboard: {}", dashboard_.url());
      if (!dashboard_.chartJsAvailable())
        log_->warn("Chart.js not found under {} (apt-get install libjs-chart.js): the dashboard shows no charts",
                   config_.monitor.dashboard.scripts_dir);
    } else {
      log_->warn("dashboard off: {}", error);
    }
  }
  log_->info("listening on SIM domain {} and TEAM domain {}; live view as {}", config_.dds.sim_domain,
             config_.dds.team_domain, terminal_.redraws() ? "a table redrawn in place" : "plain lines");
  double last_report = start_s_, last_dashboard = start_s_;
  double final_at = 0.0, idle_since = 0.0;
  while (!util::Shutdown::requested()) {
    if (framesPending() == 0) util::Shutdown::sleepFor(std::chrono::milliseconds(50));
    poll();
    evaluatePending(config_.monitor.evaluation_budget_s);
    collectReachable(0.0);
    const double now = util::steadySeconds();
    if (final_seen_ && final_at == 0.0) final_at = now;
    if (now - last_report >= config_.monitor.print_period_s) {
      report(now);
      last_report = now;
    }
    if (now - last_dashboard >= config_.monitor.dashboard.update_period_s) {
      publishDashboard(now);
      last_dashboard = now;
    }
    if (final_at == 0.0) continue;
    // After the final tick: evaluate the backlog, then drain a little longer.
    if (framesPending() > 0) idle_since = 0.0;
    else if (idle_since == 0.0) idle_since = now;
    // Then the robots' last reports: each drains until its team agrees (robot.drain_timeout_s at most).
    const bool robots_heard = allRobotsFinished() || now - final_at >= config_.robot.drain_timeout_s + config_.monitor.drain_after_final_s;
    if (idle_since > 0.0 && now - idle_since >= config_.monitor.drain_after_final_s && robots_heard) break;
    if (now - final_at >= config_.monitor.max_backlog_drain_s + config_.monitor.drain_after_final_s) {
      log_->warn("{} frames still unevaluated {:.0f} s after the final tick: dropped", framesPending(), now - final_at);
      break;
    }
  }
  poll();
  if (backlog_) backlog_->dropAll();
  if (reachable_job_ && !reachable_job_->done() && !util::Shutdown::requested()) {
    log_->info("waiting up to {:.0f} s for the reachable volume", config_.monitor.coverage.max_wait_s);
    collectReachable(config_.monitor.coverage.max_wait_s);
    if (reachable_job_) log_->warn("the reachable volume is still being computed: no coverage in this run's outputs");
  }
  collectReachable(0.0);
  const double now = util::steadySeconds();
  report(now);
  publishDashboard(now, true);
  run_wall_s_ = now - start_s_;  // the summary's span: start to end of listening (not the plots)
  run_cpu_s_ = processCpuSeconds();
  finishRecording();
  if (!run_dir_.empty()) writeOutputs();
  if (!dashboard_.url().empty() && config_.monitor.dashboard.linger_s > 0.0) {
    log_->info("dashboard: serving the final state for {:.0f} s more", config_.monitor.dashboard.linger_s);
    const double until = util::steadySeconds() + config_.monitor.dashboard.linger_s;
    while (!util::Shutdown::requested() && util::steadySeconds() < until) util::Shutdown::sleepFor(std::chrono::milliseconds(100));
  }
  dashboard_.stop();
}

void MonitorApp::writeOutputs() {
  // monitor.json first: the launcher stops the monitor launch.grace_s after world_sim ends, and
  // the screenshot and the plots (child processes, several seconds) must not cost the numbers.
  cli::writeJson(run_dir_ + "/monitor.json", summary());
  cli::writeFileAtomically(run_dir_ + "/traffic.csv", csv_);
  if (wire_seen_) cli::writeFileAtomically(run_dir_ + "/wire.csv", "wall_s,sim_s,robot,packets,wire_bytes,wire_bytes_per_s\n" + wire_csv_);
  cli::writeFileAtomically(run_dir_ + "/robots.csv", robots_.csv().empty() ? std::string(RobotTracker::kCsvHeader) : robots_.csv());
  if (grid_) {
    cli::writeFileAtomically(run_dir_ + "/entropy.csv", metrics_.csv());
    if (coverage_on_) cli::writeFileAtomically(run_dir_ + "/coverage.csv", coverage_.csv());
    if (writeGridBt(*grid_, run_dir_ + "/evaluation_grid.bt") != GridFileStatus::kOk)
      log_->error("could not write {}/evaluation_grid.bt", run_dir_);
  }
  if (util::Shutdown::requested()) {
    log_->info("stop requested: dashboard screenshot and plots skipped");
    return;
  }
  if (config_.monitor.dashboard.screenshot && !dashboard_.url().empty()) takeScreenshot();
  if (config_.monitor.plots) runPlots();
}

nlohmann::json MonitorApp::summary() {
  nlohmann::json robots = nlohmann::json::object();
  for (const TrafficRow& r : meter_.rows(sim_s_)) {
    robots[std::to_string(r.robot)]["topics"][r.topic] = {{"samples", r.totals.samples}, {"payload_bytes", r.totals.bytes}};
  }
  for (const auto& [robot, t] : last_telemetry_) robots[std::to_string(robot)]["last_telemetry"] = t;
  nlohmann::json topics = nlohmann::json::object();
  for (const TrafficRow& r : meter_.totalsByTopic(sim_s_))
    topics[r.topic] = {{"samples", r.totals.samples}, {"payload_bytes", r.totals.bytes}};
  nlohmann::json out = {{"last_tick", last_tick_}, {"final_tick_seen", final_seen_}, {"simulated_s", sim_s_},
                        {"wall_s", util::steadySeconds() - start_s_}, {"robots", robots}, {"topics", topics}};
  if (grid_) {
    out["exploration"] = metrics_.summary();
    out["exploration"]["frames_evaluated"] = framesEvaluated();
    out["exploration"]["box_cells"] = grid_->initialEntropyBits();
  }
  out["summary"] = runSummary();
  return out;
}

}  // namespace murmur::monitor
