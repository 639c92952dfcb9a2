#include "deploy/launcher/launcher.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "common/cli/process_options.h"
#include "common/config/scenario_document.h"
#include "common/util/shutdown.h"
#include "common/util/steady_clock.h"
#include "world_sim/scene/world_config.h"

namespace murmur::launch {
namespace fs = std::filesystem;
namespace {

/// Does a datagram sent to `group` out of 127.0.0.1 (TTL 0: it never leaves the host) come back
/// to a socket that joined the group on 127.0.0.1? Needs no privileges and changes nothing.
bool loopbackMulticastWorks(const std::string& group) {
  in_addr group_addr{}, lo{};
  if (inet_pton(AF_INET, group.c_str(), &group_addr) != 1 || inet_pton(AF_INET, "127.0.0.1", &lo) != 1) return false;
  const int rx = ::socket(AF_INET, SOCK_DGRAM, 0);
  const int tx = ::socket(AF_INET, SOCK_DGRAM, 0);
  bool ok = rx >= 0 && tx >= 0;
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_addr.s_addr = htonl(INADDR_ANY);
  socklen_t length = sizeof at;
  ip_mreq join{group_addr, lo};
  const unsigned char ttl = 0;
  ok = ok && ::bind(rx, reinterpret_cast<sockaddr*>(&at), sizeof at) == 0 &&
       ::getsockname(rx, reinterpret_cast<sockaddr*>(&at), &length) == 0 &&
       ::setsockopt(rx, IPPROTO_IP, IP_ADD_MEMBERSHIP, &join, sizeof join) == 0 &&
       ::setsockopt(tx, IPPROTO_IP, IP_MULTICAST_IF, &lo, sizeof lo) == 0 &&
       ::setsockopt(tx, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl) == 0;
  bool delivered = false;
  at.sin_addr = group_addr;  // same (ephemeral) port, the group's address
  for (int attempt = 0; ok && !delivered && attempt < 3; ++attempt) {
    const char probe[] = "murmur-loopback-multicast-probe";
    if (::sendto(tx, probe, sizeof probe, 0, reinterpret_cast<sockaddr*>(&at), sizeof at) < 0) break;
    pollfd p{rx, POLLIN, 0};
    if (::poll(&p, 1, 200) == 1) {
      char buf[64];
      delivered = ::recv(rx, buf, sizeof buf, 0) == static_cast<ssize_t>(sizeof probe);
    }
  }
  if (rx >= 0) ::close(rx);
  if (tx >= 0) ::close(tx);
  return delivered;
}

/// True if every TEAM interface is a loopback address (the on-host default).
bool loopbackOnly(const std::vector<std::string>& interfaces) {
  return !interfaces.empty() &&
         std::all_of(interfaces.begin(), interfaces.end(), [](const std::string& a) { return a.rfind("127.", 0) == 0; });
}

std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

nlohmann::json readJsonOrNull(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return {{"error", "unreadable " + path}};
  }
}

}  // namespace

std::vector<std::string> defaultGeofence(const scene::WorldConfig& world, const PlanningFenceKeys& planning) {
  if (planning.hasGeofence()) return {};
  const scene::World loaded = scene::loadWorld(world);
  const auto vec = [](const Eigen::Vector3d& v) {
    std::ostringstream out;
    out << std::setprecision(9) << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
    return out.str();
  };
  return {"planning.geofence_min_m=" + vec(loaded.bounds_W.min()), "planning.geofence_max_m=" + vec(loaded.bounds_W.max())};
}

Launcher::Launcher(LauncherOptions options) : options_(std::move(options)) {}

std::vector<std::string> Launcher::commonArgs() const {
  return {"--scenario", scenario_copy_, "--run-dir", run_dir_, "--log-level", options_.log_level};
}

void Launcher::prepare() {
  std::vector<std::string> overrides = options_.overrides;
  if (options_.domain_base >= 0) {
    overrides.push_back("dds.sim_domain=" + std::to_string(options_.domain_base));
    overrides.push_back("dds.team_domain=" + std::to_string(options_.domain_base + 1));
  }
  auto load = [&] {
    return options_.scenario_path.empty() ? config::ScenarioDocument::parse("{}", overrides)
                                          : config::ScenarioDocument::loadFile(options_.scenario_path, overrides);
  };
  config::ScenarioDocument doc = load();
  doc.read(config_);
  // On the host, TEAM user data by loopback multicast: one datagram per sample reaches every
  // reader (as on a radio or the namespace bridge) instead of one unicast copy per reader.
  const netns::EmulationConfig& network = config_.launch.network;
  if (network.mode != netns::NetworkMode::kNetns && network.loopback_data_multicast && config_.dds.team.data_multicast.empty() &&
      loopbackOnly(config_.dds.team.interfaces)) {
    if (loopbackMulticastWorks(network.team_data_multicast)) {
      overrides.push_back("dds.team.data_multicast=" + network.team_data_multicast);
      doc = load();
      doc.read(config_);
      notes() << "[launch] TEAM user data by loopback multicast (" << network.team_data_multicast
                << "; --set launch.network.loopback_data_multicast=false sends one copy per reader)\n" << std::flush;
    } else {
      notes() << "[launch] loopback multicast does not work here: TEAM user data goes once per reader (unicast)\n" << std::flush;
    }
  }
  // Without a geofence the robots would value what lies outside the world (an open-topped
  // building, a mine's rock): the world's bounds are the default, for the robots and the monitor.
  const std::vector<std::string> fence = defaultGeofence(
      config_.world.resolved([&](const std::string& p) { return doc.resolvePath(p); }), config_.planning);
  if (!fence.empty()) {
    overrides.insert(overrides.end(), fence.begin(), fence.end());
    doc = load();
    doc.read(config_);
    notes() << "[launch] no geofence in the scenario: the world's bounds are the robots' geofence (" << fence[0] << ", "
              << fence[1] << ")\n" << std::flush;
  }
  // The monitor owns its section; the launcher only needs the dashboard's port to print its URL.
  try {
    const YAML::Node monitor = doc.root()["monitor"];
    const YAML::Node dashboard = monitor && monitor.IsMap() ? monitor["dashboard"] : YAML::Node();
    const YAML::Node port = dashboard && dashboard.IsMap() ? dashboard["port"] : YAML::Node();
    if (port && port.IsScalar()) dashboard_port_ = port.as<int>();
    const YAML::Node terminal = monitor && monitor.IsMap() ? monitor["terminal"] : YAML::Node();
    const YAML::Node mode = terminal && terminal.IsMap() ? terminal["mode"] : YAML::Node();
    if (mode && mode.IsScalar()) monitor_terminal_mode_ = mode.as<std::string>();
  } catch (const YAML::Exception&) {
    // the monitor's own --check reports a malformed section
  }
  run_dir_ = options_.run_dir.empty() ? options_.runs_dir + "/" + timestamp() + "-" + config_.common.name : options_.run_dir;
  fs::create_directories(run_dir_ + "/logs");
  run_dir_ = fs::canonical(run_dir_).string();
  scenario_copy_ = run_dir_ + "/scenario.yaml";
  cli::writeFileAtomically(scenario_copy_, doc.text() + "\n");
}

std::vector<ProcessSpec> Launcher::plan() const {
  std::vector<ProcessSpec> specs;
  auto make = [&](const std::string& name, const std::string& role, const std::string& exe, std::vector<std::string> extra) {
    ProcessSpec spec{name, role, {options_.bin_dir + "/" + exe}, run_dir_ + "/logs/" + name + ".log"};
    for (const std::string& a : commonArgs()) spec.argv.push_back(a);
    for (const std::string& a : extra) spec.argv.push_back(a);
    specs.push_back(std::move(spec));
  };
  make("world_sim", "world_sim", "world_sim", {});
  for (int id = 1; id <= config_.common.team.robots; ++id) make("robot_" + std::to_string(id), "robot", "robot_agent", {"--id", std::to_string(id)});
  if (config_.launch.monitor) {
    const bool live = supervisor_.consoleMode() == ConsoleMode::kLiveView;
    make("monitor", "monitor", "monitor", live && monitor_terminal_mode_ == "auto" ? std::vector<std::string>{"--set", "monitor.terminal.mode=table"}
                                                                                    : std::vector<std::string>{});
    specs.back().live_view = live;
  }
  return specs;
}

bool Launcher::checkScenario() {
  // Every process validates the sections it owns; run each once with --check.
  std::vector<std::pair<std::string, std::vector<std::string>>> checks = {
      {"world_sim", {}}, {"robot_agent", {"--id", "1"}}, {"monitor", {}}};
  bool ok = true;
  for (const auto& [exe, extra] : checks) {
    ProcessSupervisor checker;
    ProcessSpec spec{"check " + exe, "check", {options_.bin_dir + "/" + exe, "--scenario", scenario_copy_, "--check"},
                     run_dir_ + "/logs/check_" + exe + ".log"};
    for (const std::string& a : extra) spec.argv.push_back(a);
    std::ofstream(spec.log_path).close();
    checker.setConsoleMode(ConsoleMode::kLogOnly);  // its effective configuration stays in the log
    checker.start(spec);
    bool done = false;
    while (!done) checker.pump(100, [&](const ProcessSupervisor::Child& c) {
        done = true;
        if (c.exit->success()) return;
        ok = false;
        std::ifstream log(spec.log_path);
        for (std::string line; std::getline(log, line);) std::cerr << "[" << spec.name << "] " << line << "\n";
      });
  }
  return ok;
}

RunStatus Launcher::supervise() {
  bool world_done = false, robot_died = false, monitor_failed = false, world_failed = false;
  double world_end = 0.0, term_sent = 0.0;
  bool interrupted = false;
  auto on_exit = [&](const ProcessSupervisor::Child& c) {
    const ProcessExit& e = *c.exit;
    const bool stopping = interrupted || term_sent > 0.0;
    if (c.spec.role == "world_sim") {
      world_done = true;
      world_end = util::steadySeconds();
      world_failed = !e.success() && !stopping;
      say("world_sim " + e.describe() + (world_failed ? ": stopping the run" : ""));
    } else if (!e.success() && !stopping) {
      say(c.spec.name + " died: " + e.describe() + (c.spec.role == "robot" ? "; the team carries on" : ""));
      deaths_.push_back({{"process", c.spec.name}, {"pid", c.pid}, {"exit_code", e.exit_code}, {"signal", e.signal}});
      if (c.spec.role == "robot") robot_died = true;
      if (c.spec.role == "monitor") monitor_failed = true;
    } else {
      say(c.spec.name + " " + e.describe());
    }
  };
  while (supervisor_.anyRunning()) {
    supervisor_.pump(100, on_exit);
    const double now = util::steadySeconds();
    if (netns_) netns_->update(now - processes_start_);
    if (util::Shutdown::requested() && !interrupted) {
      interrupted = true;
      say("stop requested: forwarding SIGTERM to every process");
      supervisor_.signalAll(SIGTERM);
      term_sent = now;
    }
    if (world_done && term_sent == 0.0 && (world_failed || now - world_end > config_.launch.grace_s)) {
      if (supervisor_.anyRunning()) say("world_sim has ended: stopping the remaining processes");
      supervisor_.signalAll(SIGTERM);
      term_sent = now;
    }
    if (term_sent > 0.0 && now - term_sent > config_.launch.kill_after_s) {
      supervisor_.signalAll(SIGKILL);
      term_sent = now;  // keep killing until reaped
    }
  }
  if (interrupted) return RunStatus::kInterrupted;
  if (world_failed) return RunStatus::kWorldSimFailed;
  if (robot_died) return RunStatus::kRobotDied;
  if (monitor_failed) return RunStatus::kMonitorFailed;
  return RunStatus::kOk;
}

void Launcher::writeSummary(RunStatus status, double wall_s) {
  nlohmann::json processes = nlohmann::json::array();
  for (const auto& c : supervisor_.children()) {
    processes.push_back({{"name", c.spec.name}, {"role", c.spec.role}, {"pid", c.pid},
                         {"exit_code", c.exit ? c.exit->exit_code : -1}, {"signal", c.exit ? c.exit->signal : 0},
                         {"cpu_s", c.exit && c.exit->cpu_s >= 0.0 ? nlohmann::json(c.exit->cpu_s) : nlohmann::json(nullptr)}});
  }
  nlohmann::json summary = {{"scenario", config_.common.name},
                            {"run_dir", run_dir_},
                            {"robots", config_.common.team.robots},
                            {"status", static_cast<int>(status)},
                            {"wall_s", wall_s},
                            {"processes", processes},
                            {"deaths", deaths_},
                            {"world_sim", readJsonOrNull(run_dir_ + "/world_sim.json")},
                            {"monitor", readJsonOrNull(run_dir_ + "/monitor.json")},
                            {"network", readJsonOrNull(run_dir_ + "/network.json")}};
  // The run report (docs/monitor.md) at the top level: the monitor's summary plus what only
  // world_sim knows (collisions and each of them, the outcome).
  const nlohmann::json& monitor = summary["monitor"];
  if (monitor.is_object() && monitor.contains("summary") && monitor["summary"].is_object()) {
    for (const auto& [key, value] : monitor["summary"].items())
      if (!summary.contains(key)) summary[key] = value;
  }
  const nlohmann::json& world = summary["world_sim"];
  if (world.is_object()) {
    if (world.contains("collisions")) summary["collisions"] = world["collisions"];
    if (world.contains("outcome")) summary["outcome"] = world["outcome"];
    // Each contact: world_sim.json's collision events without their "event" tag.
    nlohmann::json contacts = nlohmann::json::array();
    for (const nlohmann::json& e : world.value("events", nlohmann::json::array())) {
      if (!e.is_object() || e.value("event", "") != "collision") continue;
      nlohmann::json contact = e;
      contact.erase("event");
      contacts.push_back(std::move(contact));
    }
    summary["collision_events"] = std::move(contacts);
  }
  cli::writeJson(run_dir_ + "/summary.json", summary);
}

RunStatus Launcher::startAndSupervise() {
  std::vector<ProcessSpec> specs = plan();
  const netns::EmulationConfig& network = config_.launch.network;
  if (network.mode == netns::NetworkMode::kNetns) {
    const std::string prefix = network.prefix.empty() ? "murmur" + std::to_string(getpid() % 100000) : network.prefix;
    netns_ = std::make_unique<NetnsSession>(network, config_.common.team.robots, prefix, options_.bin_dir);
    netns_->up();
    netns_->openControl(run_dir_ + "/netns.ctl");
    // plan() order: world_sim, robots 1..N, then the monitor.
    for (std::size_t i = 0; i < specs.size(); ++i)
      netns_->place(specs[i], specs[i].role == "robot" ? static_cast<int>(i) : 0);
  }
  nlohmann::json pids = nlohmann::json::object();
  processes_start_ = util::steadySeconds();
  for (const ProcessSpec& spec : specs) {
    const std::size_t index = supervisor_.start(spec);
    pids[spec.name] = supervisor_.children()[index].pid;
  }
  cli::writeJson(run_dir_ + "/processes.json", pids);
  say("started world_sim, " + std::to_string(config_.common.team.robots) + " robots" +
      (config_.launch.monitor ? " and the monitor" : "") + (netns_ ? " in their network namespaces" : ""));
  if (netns_ && config_.launch.monitor && dashboard_port_ > 0) forwardDashboard();
  if (supervisor_.consoleMode() == ConsoleMode::kLiveView)
    say("live table below; the processes' output is in " + run_dir_ + "/logs/ (their warnings and errors are shown here)");
  return supervise();
}

void Launcher::forwardDashboard() {
  // The monitor's dashboard listens on the loopback of the run's host namespace: forward the
  // same port here so that a browser on this machine reaches it.
  const std::string ns = netns_->prefix() + "-host";
  try {
    dashboard_forward_ =
        std::make_unique<NamespaceForward>(ns, static_cast<std::uint16_t>(dashboard_port_), static_cast<std::uint16_t>(dashboard_port_));
    say("dashboard: http://127.0.0.1:" + std::to_string(dashboard_forward_->hostPort()) + "/ (forwarded into namespace " + ns + ")");
  } catch (const std::exception& e) {
    std::cerr << "murmur_launch: the dashboard in namespace " << ns << " is not reachable from here: " << e.what()
              << " (ip netns exec " << ns << " curl http://127.0.0.1:" << dashboard_port_ << "/ reaches it)\n";
  }
}

std::ostream& Launcher::notes() const { return options_.check_only ? std::cerr : std::cout; }

RunStatus Launcher::checkOnly() {
  const bool temporary = options_.run_dir.empty();
  if (temporary) {
    std::string pattern = (fs::temp_directory_path() / "murmur-check-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      std::cerr << "murmur_launch: cannot create a temporary folder for the checks: " << std::strerror(errno) << "\n";
      return RunStatus::kBadScenario;
    }
    options_.run_dir = pattern;
  }
  RunStatus status = RunStatus::kOk;
  try {
    prepare();
    if (checkScenario()) {
      std::cout << config::ScenarioDocument::effective(config_) << "\n";
    } else {
      std::cerr << "murmur_launch: the scenario was rejected (see the messages above)\n";
      status = RunStatus::kBadScenario;
    }
  } catch (const std::exception& e) {
    std::cerr << "murmur_launch: " << e.what() << "\n";
    status = RunStatus::kBadScenario;
  }
  if (temporary) {
    std::error_code ignored;
    fs::remove_all(options_.run_dir, ignored);
  }
  return status;
}

RunStatus Launcher::run() {
  if (options_.check_only) return checkOnly();
  const double start = util::steadySeconds();
  try {
    prepare();
  } catch (const std::exception& e) {
    std::cerr << "murmur_launch: " << e.what() << "\n";
    return RunStatus::kBadScenario;
  }
  const bool netns = config_.launch.network.mode == netns::NetworkMode::kNetns;
  if (config_.launch.monitor && dashboard_port_ > 0 && !netns) say("dashboard: http://127.0.0.1:" + std::to_string(dashboard_port_) + "/");
  say("run folder " + run_dir_);
  if (!checkScenario()) {
    std::cerr << "murmur_launch: the scenario was rejected (see the messages above)\n";
    return RunStatus::kBadScenario;
  }
  say("effective configuration of each process: " + run_dir_ + "/logs/check_{world_sim,robot_agent,monitor}.log (and at the top of its own log)");
  // On a terminal the monitor's table is redrawn in place under our messages (docs/monitor.md).
  if (::isatty(STDOUT_FILENO) == 1 && config_.launch.monitor && monitor_terminal_mode_ != "plain")
    supervisor_.setConsoleMode(ConsoleMode::kLiveView);
  util::Shutdown::installSignalHandlers();
  RunStatus status = RunStatus::kOk;
  try {
    status = startAndSupervise();
  } catch (const std::exception& e) {
    // Set-up failures (namespaces, fork): the destructors below stop what was started.
    std::cerr << "murmur_launch: " << e.what() << "\n";
    status = RunStatus::kNetworkFailed;
    supervisor_.signalAll(SIGKILL);
    while (supervisor_.anyRunning()) supervisor_.pump(100, [](const ProcessSupervisor::Child&) {});
  }
  dashboard_forward_.reset();  // before its namespace goes
  if (netns_) {
    if (netns_->isUp()) cli::writeJson(run_dir_ + "/network.json", netns_->report(util::steadySeconds() - processes_start_));
    netns_->down();
    say("network namespaces " + netns_->prefix() + "-* removed");
    netns_.reset();
  }
  writeSummary(status, util::steadySeconds() - start);
  const char* verdict = status == RunStatus::kOk ? "completed" : status == RunStatus::kInterrupted ? "interrupted" : "FAILED";
  if (supervisor_.consoleMode() == ConsoleMode::kLiveView && supervisor_.notableLines() > 0)
    say(std::to_string(supervisor_.notableLines()) + " warning or error lines from the processes (shown above); their logs: " + run_dir_ + "/logs/");
  say(std::string("run ") + verdict + " (status " + std::to_string(static_cast<int>(status)) + "); summary in " + run_dir_ + "/summary.json");
  return status;
}

}  // namespace murmur::launch
