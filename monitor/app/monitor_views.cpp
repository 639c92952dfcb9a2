// MonitorApp's views of its state: the live table, the dashboard document, the run summary,
// and the end-of-run plots and screenshot.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <tuple>

#include "common/util/steady_clock.h"
#include "monitor/app/monitor_app.h"
#include "monitor/app/run_summary.h"
#include "monitor/dashboard/headless_browser.h"

namespace murmur::monitor {

namespace {

/// The payload kinds of the outputs: map_delta is components + supports (docs/monitor.md).
constexpr const char* kKinds[] = {"map_delta", kComponentsKind, kSupportsKind, "view_delta", "telemetry", "point_delta"};
constexpr const char* kStatisticsKind = "statistics";

/// Wire bytes per kind as JSON: the payload kinds, statistics, protocol and the total.
nlohmann::json wireKindsJson(const WireByKind& w, double total) {
  nlohmann::json j = nlohmann::json::object();
  for (const char* kind : kKinds) j[kind] = kindBytes(w, kind);
  j[kStatisticsKind] = kindBytes(w, kStatisticsKind);
  j["protocol"] = w.protocol;
  j["total"] = total;
  return j;
}

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string plotScript() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && std::filesystem::exists(exe.parent_path() / "plot_run.py")) return (exe.parent_path() / "plot_run.py").string();
  if (std::filesystem::exists(MURMUR_MONITOR_PLOT_SCRIPT)) return MURMUR_MONITOR_PLOT_SCRIPT;
  return "";
}

}  // namespace

std::map<int, RobotWire> MonitorApp::wireByKind() {
  std::map<int, RobotWire> out;
  if (!wire_seen_) return out;
  const std::map<int, WireTotals> measured = wire_.perRobot(sim_s_);
  std::map<int, std::map<std::string, KindLoad>> totals, rates;
  for (const TrafficRow& r : meter_.rows(sim_s_)) {
    if (measured.find(r.robot) == measured.end()) continue;
    // Every robot and the monitor read map, view and telemetry deltas (and the E2 robots the
    // point deltas): unicast sends each sample once per reader participant, a multicast group once.
    const double copies = config_.dds.team.data_multicast.empty() ? std::max(1, config_.common.team.robots) : 1.0;
    totals[r.robot][r.topic] = {static_cast<double>(r.totals.samples), static_cast<double>(r.totals.bytes), copies};
    rates[r.robot][r.topic] = {r.rates.samples_per_s, r.rates.bytes_per_s, copies};
  }
  // A MapDelta is apportioned as its two kinds (components, supports), never as a third.
  for (auto* loads : {&totals, &rates}) {
    for (auto& [robot, kinds] : *loads) {
      auto map = kinds.find("map_delta");
      if (map == kinds.end()) continue;
      const KindLoad whole = map->second;
      kinds.erase(map);
      const double components = kinds.count(kComponentsKind) ? kinds.at(kComponentsKind).payload_bytes : 0.0;
      const double supports = kinds.count(kSupportsKind) ? kinds.at(kSupportsKind).payload_bytes : 0.0;
      std::tie(kinds[kComponentsKind], kinds[kSupportsKind]) = splitMapDeltaLoad(whole, components, supports);
    }
  }
  for (const auto& [robot, w] : measured) {
    const double per_sample = w.statistics_samples > 0 ? static_cast<double>(w.statistics_bytes) / static_cast<double>(w.statistics_samples) : 0.0;
    totals[robot][kStatisticsKind] = {static_cast<double>(w.statistics_samples), static_cast<double>(w.statistics_bytes), 1.0};
    rates[robot][kStatisticsKind] = {per_sample > 0.0 ? w.statistics_bytes_per_s / per_sample : 0.0, w.statistics_bytes_per_s, 1.0};
    RobotWire& rw = out[robot];
    rw.measured = w;
    rw.total = apportioner_.apportion(static_cast<double>(w.bytes), totals[robot]);
    rw.rate = apportioner_.apportion(w.bytes_per_s, rates[robot]);
  }
  return out;
}

LiveView MonitorApp::liveView() {
  LiveView v;
  v.sim_s = sim_s_;
  v.duration_s = config_.common.duration_s;
  if (grid_) v.explored_fraction = grid_->entropyReductionBits() / std::max(1.0, grid_->initialEntropyBits());
  if (coverage_.ready()) {
    v.reachable_fraction = coverage_.fraction();
    v.reachable_m3 = coverage_.reachable_m3();
  }
  v.reachable_computing = reachable_job_ != nullptr;
  v.frames_evaluated = framesEvaluated();
  v.frames_dropped = framesDropped();
  std::map<int, LiveRobotRow> rows;
  for (int r = 1; r <= config_.common.team.robots; ++r) rows[r] = LiveRobotRow{.robot = r, .state = "?"};
  for (const TrafficRow& t : meter_.rows(sim_s_)) {
    LiveRobotRow& row = rows[t.robot];
    row.robot = t.robot;
    const double kBps = t.rates.bytes_per_s / 1000.0;
    if (t.topic == kComponentsKind) row.components_kBps = kBps;
    else if (t.topic == kSupportsKind) row.supports_kBps = kBps;
    else if (t.topic == "view_delta") row.view_kBps = kBps;
    else if (t.topic == "telemetry") row.telemetry_kBps = kBps;
    else if (t.topic == "point_delta") row.points_kBps = kBps;
  }
  for (const auto& [robot, w] : wireByKind()) {
    LiveRobotRow& row = rows[robot];
    row.robot = robot;
    row.wire_kBps = w.measured.bytes_per_s / 1000.0;
    auto kind = [&](const char* k) { auto it = w.rate.kinds.find(k); return it == w.rate.kinds.end() ? 0.0 : it->second / 1000.0; };
    row.components_wire_kBps = kind(kComponentsKind);
    row.supports_wire_kBps = kind(kSupportsKind);
    row.view_wire_kBps = kind("view_delta");
    row.telemetry_wire_kBps = kind("telemetry");
    row.points_wire_kBps = kind("point_delta");
    row.statistics_wire_kBps = kind(kStatisticsKind);
    row.protocol_wire_kBps = w.rate.protocol / 1000.0;
  }
  for (const auto& [robot, s] : robots_.latest()) {
    LiveRobotRow& row = rows[robot];
    row.robot = robot;
    row.state = s.state;
    row.components = s.components;
    row.views = s.views;
  }
  for (auto& [robot, row] : rows) v.robots.push_back(row);
  return v;
}

nlohmann::json MonitorApp::dashboardState(double now_s) {
  const std::map<int, RobotWire> wire = wireByKind();
  LivePoint point;
  point.sim_s = sim_s_;
  point.wire_bytes = wire_seen_ ? 0.0 : -1.0;
  for (const auto& [robot, w] : wire) point.wire_bytes += static_cast<double>(w.measured.bytes);
  std::map<int, nlohmann::json> robots;
  for (int r = 1; r <= config_.common.team.robots; ++r) {
    nlohmann::json rates = nlohmann::json::object(), bytes = nlohmann::json::object();
    for (const char* kind : kKinds) rates[kind] = 0.0, bytes[kind] = 0;
    robots[r] = {{"robot", r}, {"state", "?"}, {"p_W", nullptr}, {"yaw_rad", 0.0}, {"components", 0}, {"views", 0},
                 {"trail", nlohmann::json::array()}, {"payload_bytes_per_s", rates}, {"payload_bytes", bytes},
                 {"wire_bytes_per_s", nullptr}, {"wire_bytes", nullptr}, {"wire_bytes_per_s_by_kind", nullptr},
                 {"wire_bytes_by_kind", nullptr}, {"novel_points_bytes", 0}, {"raw_depth_bytes", 0}};
  }
  for (const TrafficRow& t : meter_.rows(sim_s_)) {
    if (!robots.count(t.robot)) continue;  // a robot id outside the team: counted in the CSV only
    robots[t.robot]["payload_bytes_per_s"][t.topic] = t.rates.bytes_per_s;
    robots[t.robot]["payload_bytes"][t.topic] = t.totals.bytes;
    point.payload_bytes_per_s[t.robot][t.topic] = t.rates.bytes_per_s;
    if (!isMapDeltaPart(t.topic)) point.payload_bytes += static_cast<double>(t.totals.bytes);  // a MapDelta once
  }
  for (const auto& [robot, w] : wire) {
    if (!robots.count(robot)) continue;
    robots[robot]["wire_bytes_per_s"] = w.measured.bytes_per_s;
    robots[robot]["wire_bytes"] = w.measured.bytes;
    robots[robot]["wire_bytes_per_s_by_kind"] = wireKindsJson(w.rate, w.measured.bytes_per_s);
    robots[robot]["wire_bytes_by_kind"] = wireKindsJson(w.total, static_cast<double>(w.measured.bytes));
  }
  for (const auto& [robot, s] : robots_.latest()) {
    if (!robots.count(robot)) continue;
    nlohmann::json& j = robots[robot];
    j["state"] = s.state;
    j["p_W"] = {s.p_W.x(), s.p_W.y(), s.p_W.z()};
    j["yaw_rad"] = s.yaw_rad;
    j["components"] = s.components;
    j["views"] = s.views;
    j["novel_points_bytes"] = s.novel_points_bytes;
    j["raw_depth_bytes"] = s.raw_depth_bytes;
    nlohmann::json trail = nlohmann::json::array();
    for (const Eigen::Vector3d& p : robots_.trail(robot)) trail.push_back({p.x(), p.y(), p.z()});
    j["trail"] = trail;
    point.novel_points_bytes += static_cast<double>(s.novel_points_bytes);
    point.raw_depth_bytes += static_cast<double>(s.raw_depth_bytes);
  }
  history_.add(point);
  nlohmann::json robot_list = nlohmann::json::array();
  for (auto& [r, j] : robots) robot_list.push_back(j);
  nlohmann::json entropy = nullptr;
  if (grid_) {
    nlohmann::json series = nlohmann::json::array();
    for (const EntropySample& e : metrics_.samples()) series.push_back({e.sim_s, e.entropy_reduction_bits});
    entropy = {{"box_bits", grid_->initialEntropyBits()},
               {"reduction_bits", grid_->entropyReductionBits()},
               {"fraction_of_box", grid_->entropyReductionBits() / std::max(1.0, grid_->initialEntropyBits())},
               {"series", series}};
  }
  nlohmann::json coverage = nullptr;
  if (coverage_on_) {
    // At most about kCoveragePoints points: every n-th sample and the last.
    constexpr std::size_t kCoveragePoints = 1000;
    const std::vector<CoverageSample>& samples = coverage_.samples();
    const std::size_t step = samples.size() / kCoveragePoints + 1;
    const double cells = coverage_.ready() ? static_cast<double>(coverage_.reachable()->cellCount()) : 0.0;
    nlohmann::json series = nlohmann::json::array();
    for (std::size_t i = 0; i < samples.size(); i += step)
      series.push_back({samples[i].sim_s, cells > 0.0 ? static_cast<double>(samples[i].observed_cells) / cells : 0.0});
    if (!samples.empty() && (samples.size() - 1) % step != 0) series.push_back({samples.back().sim_s, coverage_.fraction()});
    coverage = {{"computing", reachable_job_ != nullptr},
                {"reachable_m3", coverage_.ready() ? nlohmann::json(coverage_.reachable_m3()) : nlohmann::json(nullptr)},
                {"observed_m3", coverage_.ready() ? nlohmann::json(coverage_.observed_m3()) : nlohmann::json(nullptr)},
                {"reachable_fraction", coverage_.ready() ? nlohmann::json(coverage_.fraction()) : nlohmann::json(nullptr)},
                {"series", series}};
  }
  return {{"schema_version", 1},
          {"scenario", config_.common.name},
          {"config_name", config_.monitor.config_name.empty() ? config_.common.name : config_.monitor.config_name},
          {"wall_s", now_s - start_s_},
          {"sim_s", sim_s_},
          {"duration_s", config_.common.duration_s},
          {"final", final_seen_},
          {"world_box", {{"min_W", {bounds_W_.min().x(), bounds_W_.min().y(), bounds_W_.min().z()}},
                         {"max_W", {bounds_W_.max().x(), bounds_W_.max().y(), bounds_W_.max().z()}}}},
          {"entropy", entropy},
          {"coverage", coverage},
          {"robots", robot_list},
          {"history", history_.json()},
          {"views", team_map_.viewsJson()},
          {"components_total", components_overheard_},
          {"ellipses_total", team_map_.ellipseCount()},
          {"wire_measured", wire_seen_},
          {"frames_evaluated", framesEvaluated()},
          {"frames_dropped", framesDropped()}};
}

nlohmann::json MonitorApp::runSummary() {
  RunSummaryInputs in;
  in.scenario = config_.common.name;
  in.config_name = config_.monitor.config_name.empty() ? config_.common.name : config_.monitor.config_name;
  in.robots = config_.common.team.robots;
  in.simulated_s = sim_s_;
  in.wall_s = run_wall_s_ > 0.0 ? run_wall_s_ : util::steadySeconds() - start_s_;
  if (grid_) {
    in.exploration = metrics_.summary();
    in.box_bits = grid_->initialEntropyBits();
    if (coverage_on_) in.coverage = coverage_.summary();
  }
  for (const TrafficRow& r : meter_.rows(sim_s_)) in.payload[r.robot][r.topic] = r.totals;
  in.wire_measured = wire_seen_;
  for (const auto& [robot, w] : wireByKind()) {
    in.wire[robot] = w.measured;
    in.wire_by_kind[robot] = wireKindsJson(w.total, static_cast<double>(w.measured.bytes));
  }
  in.last_status = robots_.latest();
  in.components_overheard = components_overheard_;
  in.views_known = team_map_.viewCount();
  in.frames_evaluated = framesEvaluated();
  in.frames_dropped = framesDropped();
  in.frames_skipped = backlog_ ? backlog_->skipped() : 0;
  in.cpu_s = run_cpu_s_ >= 0.0 ? run_cpu_s_ : processCpuSeconds();
  return buildRunSummary(in);
}

void MonitorApp::runPlots() {
  const std::string script = plotScript();
  if (script.empty() || ::access("/usr/bin/python3", X_OK) != 0) {
    log_->info("plots skipped: {}", script.empty() ? "plot_run.py not found" : "/usr/bin/python3 not installed");
    return;
  }
  // Its output goes to our log (stderr), never into the live table on stdout.
  const std::string command = "timeout 120 /usr/bin/python3 " + shellQuote(script) + " " + shellQuote(run_dir_) + " 1>&2";
  const int status = std::system(command.c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 0) log_->info("plots written: {}/traffic.png, entropy.png", run_dir_);
  else if (code == 3) log_->info("plots skipped: python3-matplotlib is not installed");
  else log_->warn("plot script failed (exit {}): {}", code, command);
}

void MonitorApp::takeScreenshot() {
  const std::optional<std::string> browser = HeadlessBrowser::find();
  if (!browser) {
    log_->info("dashboard screenshot skipped: chromium is not installed");
    return;
  }
  const HeadlessBrowser chromium(*browser, run_dir_ + "/logs/chromium_profile");
  const BrowserRun shot = chromium.screenshot(dashboard_.url(), run_dir_ + "/dashboard.png", 2000, 30.0);
  std::error_code ec;
  std::filesystem::remove_all(run_dir_ + "/logs/chromium_profile", ec);
  if (std::filesystem::exists(run_dir_ + "/dashboard.png")) log_->info("dashboard screenshot: {}/dashboard.png", run_dir_);
  else log_->warn("dashboard screenshot failed (chromium exit {}{})", shot.exit_code, shot.timed_out ? ", timed out" : "");
}

}  // namespace murmur::monitor
