#include "deploy/launcher/netns_session.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "deploy/netns/command_runner.h"

namespace murmur::launch {
namespace {

std::string yamlList(const std::vector<std::string>& items) {
  std::string text = "[";
  for (const std::string& item : items) text += (text.size() > 1 ? "," : "") + item;
  return text + "]";
}

/// The value after `flag` in `argv`, or "".
std::string argValue(const std::vector<std::string>& argv, const std::string& flag) {
  for (std::size_t i = 0; i + 1 < argv.size(); ++i)
    if (argv[i] == flag) return argv[i + 1];
  return "";
}

/// The PKI script: $MURMUR_MAKE_CERTS, else make-certs beside the binaries (the build copies it
/// there), else deploy/security/make-certs searched upwards from the binaries' folder.
std::string findMakeCerts(const std::string& bin_dir) {
  if (const char* env = std::getenv("MURMUR_MAKE_CERTS"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  if (const std::filesystem::path beside = std::filesystem::path(bin_dir) / "make-certs";
      std::filesystem::is_regular_file(beside, ec))
    return beside.string();
  std::filesystem::path dir = std::filesystem::weakly_canonical(bin_dir, ec);
  for (int up = 0; up < 4 && !dir.empty(); ++up, dir = dir.parent_path()) {
    const std::filesystem::path candidate = dir / "deploy" / "security" / "make-certs";
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate.string();
    if (dir == dir.parent_path()) break;
  }
  return "";
}

/// DDS-Security's authentication handshake sends datagrams of about 5 KB, IP-fragmented on the
/// bridge; a tbf queue shorter than a few of them drops fragments and the handshake never
/// completes. Measured on netns_capped (40 kB/s links): 200 ms (default) no robot heard another,
/// 1000 ms the robots converged but the monitor (four handshakes at once) heard nobody, 3000 ms all.
constexpr double kSecureQueueBytes = 131072.0;

netns::EmulationConfig withHandshakeQueue(netns::EmulationConfig emulation) {
  if (!emulation.secure) return emulation;
  std::int64_t slowest = emulation.link.rate_bytes_per_s;
  for (const netns::RobotLinkConfig& entry : emulation.links)
    if (entry.link.rate_bytes_per_s > 0 && (slowest == 0 || entry.link.rate_bytes_per_s < slowest)) slowest = entry.link.rate_bytes_per_s;
  if (slowest <= 0) return emulation;
  const double needed_ms = std::min(10000.0, 1000.0 * kSecureQueueBytes / static_cast<double>(slowest));
  if (needed_ms > emulation.rate_queue_ms) {
    std::cout << "[launch] launch.network.rate_queue_ms raised from " << emulation.rate_queue_ms << " to " << needed_ms
              << " ms: the DDS-Security handshake needs " << kSecureQueueBytes / 1024.0 << " KiB of queue on a capped link\n"
              << std::flush;
    emulation.rate_queue_ms = needed_ms;
  }
  return emulation;
}

}  // namespace

NetnsSession::NetnsSession(const netns::EmulationConfig& emulation, int robots, const std::string& prefix, const std::string& bin_dir)
    : emulation_(withHandshakeQueue(emulation)),
      robots_(robots),
      bin_dir_(bin_dir),
      host_(netns::Topology(prefix, robots), emulation_, bin_dir + "/murmur_link_delayer"),
      cut_(static_cast<std::size_t>(robots), false),
      window_done_(emulation.partitions.size(), false),
      window_started_(emulation.partitions.size(), false) {}

NetnsSession::~NetnsSession() {
  if (control_fd_ >= 0) {
    close(control_fd_);
    unlink(control_path_.c_str());
  }
}

void NetnsSession::openControl(const std::string& path) {
  unlink(path.c_str());
  if (mkfifo(path.c_str(), 0600) != 0) return;
  // Read-write: the FIFO never reports end-of-file between writers.
  control_fd_ = open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  control_path_ = path;
}

void NetnsSession::pollControl(double elapsed_s) {
  if (control_fd_ < 0) return;
  char buffer[512];
  for (ssize_t n; (n = read(control_fd_, buffer, sizeof buffer)) > 0;) control_pending_.append(buffer, static_cast<std::size_t>(n));
  if (control_pending_.size() > 4096) control_pending_.clear();  // not ours: someone wrote junk without newlines
  for (std::size_t nl; (nl = control_pending_.find('\n')) != std::string::npos;) {
    std::istringstream line(control_pending_.substr(0, nl));
    control_pending_.erase(0, nl + 1);
    std::string verb;
    int robot = 0;
    line >> verb >> robot;
    if ((verb == "partition" || verb == "heal") && partition(robot, verb == "partition", elapsed_s)) continue;
    std::cout << "[launch] control: ignored '" << line.str() << "' (expected: partition N | heal N, N a robot id)\n" << std::flush;
  }
}

void NetnsSession::up() {
  host_.up();
  up_ = true;
  const netns::Topology& t = host_.topology();
  std::cout << "[launch] network namespaces " << t.prefix() << "-*: " << t.robots() << " robots on TEAM 10.77.2.0/24, SIM 10.77.1.0/24; delay by "
            << host_.delayMechanism() << "; cut a link with: murmur_netns partition --prefix " << t.prefix() << " --robot N\n"
            << std::flush;
}

const std::string& NetnsSession::ensurePki(const std::vector<std::string>& argv) {
  if (!pki_dir_.empty()) return pki_dir_;
  const std::string run_dir = argValue(argv, "--run-dir");
  const std::string scenario = argValue(argv, "--scenario");
  const std::string certs = !emulation_.certs_dir.empty() ? emulation_.certs_dir : (run_dir.empty() ? "runs/pki" : run_dir + "/pki");
  const std::string make_certs = findMakeCerts(bin_dir_);
  if (make_certs.empty())
    throw netns::NetnsError("launch.network.secure: make-certs not found in " + bin_dir_ + " nor deploy/security/ above it" +
                            " (set MURMUR_MAKE_CERTS, or --set launch.network.secure=false to run unsecured)");
  std::vector<std::string> command = {"/bin/bash", make_certs, "--robots", std::to_string(robots_), "--out", certs};
  if (!scenario.empty()) command.insert(command.end(), {"--scenario", scenario});
  const netns::CommandResult result = netns::runCommand(command);
  if (result.exit_code != 0)
    throw netns::NetnsError("launch.network.secure: " + netns::describeCommand(command) + " failed (" + std::to_string(result.exit_code) +
                            "): " + result.output);
  std::error_code ec;
  pki_dir_ = std::filesystem::absolute(certs, ec).lexically_normal().string();
  std::cout << "[launch] TEAM secured with DDS-Security, PKI in " << pki_dir_
            << " (--set launch.network.secure=false runs unsecured)\n" << std::flush;
  return pki_dir_;
}

void NetnsSession::place(ProcessSpec& spec, int robot) {
  const netns::Topology& t = host_.topology();
  const std::string ns = robot == 0 ? t.hostNamespace() : t.robotNamespace(robot);
  const std::string sim_address = robot == 0 ? netns::Topology::hostSimAddress() : netns::Topology::robotSimAddress(robot);
  const std::string team_address = robot == 0 ? netns::Topology::hostTeamAddress() : netns::Topology::robotTeamAddress(robot);
  // A robot talks to world_sim on SIM; world_sim and the monitor to every robot.
  const std::vector<std::string> sim_peers = robot == 0 ? t.simAddresses() : std::vector<std::string>{netns::Topology::hostSimAddress()};
  std::vector<std::string> overrides;
  if (emulation_.secure) {
    // Every process gets the same settings; each TEAM participant uses its own name as member
    // (robot_K, monitor) and world_sim has no TEAM participant (SIM is never secured).
    overrides.push_back("dds.security.enabled=true");
    overrides.push_back("dds.security.certs_dir=" + ensurePki(spec.argv));
  }
  std::vector<std::string> argv = netns::Topology::inNamespace(ns, spec.argv);
  argv[0] = netns::findExecutable("ip");  // the supervisor execs without a PATH search
  for (const std::string& o : {"dds.sim.interfaces=[" + sim_address + "]", "dds.sim.initial_peers=" + yamlList(sim_peers),
                               "dds.team.interfaces=[" + team_address + "]", "dds.team.initial_peers=" + yamlList(emulation_.team_initial_peers ? t.teamAddresses() : std::vector<std::string>{}),
                               // One TEAM participant per robot namespace: probing 40 ports per peer
                               // every lease/4 alone would fill a 20 kB/s radio (measured).
                               "dds.max_participants_per_host=" + std::to_string(emulation_.participants_per_namespace),
                               // The TEAM bridge is a shared medium, like a radio: one datagram per sample.
                               "dds.team.data_multicast=" + emulation_.team_data_multicast}) {
    argv.push_back("--set");
    argv.push_back(o);
  }
  for (const std::string& o : overrides) {
    argv.push_back("--set");
    argv.push_back(o);
  }
  spec.argv = std::move(argv);
}

bool NetnsSession::partition(int robot, bool cut, double elapsed_s) {
  if (robot < 1 || robot > host_.topology().robots()) return false;
  try {
    host_.partition(robot, cut);
  } catch (const netns::NetnsError& e) {
    std::cout << "[launch] " << (cut ? "partition" : "heal") << " of robot " << robot << " failed: " << e.what() << "\n" << std::flush;
    return false;
  }
  cut_[static_cast<std::size_t>(robot - 1)] = cut;
  events_.push_back({{"elapsed_s", elapsed_s}, {"robot", robot}, {"event", cut ? "partition" : "heal"}});
  std::cout << "[launch] robot " << robot << "'s TEAM link " << (cut ? "cut" : "healed") << " at " << elapsed_s << " s\n" << std::flush;
  return true;
}

void NetnsSession::update(double elapsed_s) {
  pollControl(elapsed_s);
  for (std::size_t i = 0; i < emulation_.partitions.size(); ++i) {
    const netns::PartitionWindow& w = emulation_.partitions[i];
    if (!window_started_[i] && elapsed_s >= w.start_s) {
      window_started_[i] = true;
      partition(w.robot, true, elapsed_s);
    }
    if (window_started_[i] && !window_done_[i] && elapsed_s >= w.start_s + w.duration_s) {
      window_done_[i] = true;
      partition(w.robot, false, elapsed_s);
    }
  }
  if (!samples_.empty() && elapsed_s - samples_.back().elapsed_s < 1.0) return;
  Sample sample{elapsed_s, {}};
  for (int id = 1; id <= host_.topology().robots(); ++id) sample.team.push_back(host_.teamCounters(id).value_or(netns::InterfaceCounters{}));
  samples_.push_back(std::move(sample));
}

nlohmann::json NetnsSession::report(double elapsed_s) const {
  nlohmann::json robots = nlohmann::json::array();
  for (int id = 1; id <= host_.topology().robots(); ++id) {
    const std::size_t i = static_cast<std::size_t>(id - 1);
    const netns::InterfaceCounters now = host_.teamCounters(id).value_or(netns::InterfaceCounters{});
    // The largest average over any 5 s window of the 1 s samples: what a cap must bound.
    double peak_5s = 0.0;
    for (std::size_t a = 0; a < samples_.size(); ++a)
      for (std::size_t b = a + 1; b < samples_.size(); ++b)
        if (samples_[b].elapsed_s - samples_[a].elapsed_s >= 5.0) {
          peak_5s = std::max(peak_5s, static_cast<double>(samples_[b].team[i].tx_bytes - samples_[a].team[i].tx_bytes) /
                                          (samples_[b].elapsed_s - samples_[a].elapsed_s));
          break;
        }
    const netns::LinkConfig& link = emulation_.linkOf(id);
    const netns::InterfaceCounters sim = host_.simCounters(id).value_or(netns::InterfaceCounters{});
    robots.push_back({{"robot", id},
                      {"namespace", host_.topology().robotNamespace(id)},
                      {"team_tx_bytes", now.tx_bytes},
                      {"team_tx_packets", now.tx_packets},
                      {"team_rx_bytes", now.rx_bytes},
                      {"team_rx_packets", now.rx_packets},
                      {"team_tx_bytes_per_s", elapsed_s > 0.0 ? static_cast<double>(now.tx_bytes) / elapsed_s : 0.0},
                      {"team_tx_peak_5s_bytes_per_s", peak_5s},
                      {"loss_drops", host_.lossDrops(id).value_or(0)},
                      // SIM over the bridge: discovery, plus whatever Fast DDS did not send by shared memory.
                      {"sim_rx_bytes", sim.rx_bytes},
                      {"sim_tx_bytes", sim.tx_bytes},
                      {"link", {{"loss_percent", link.loss_percent}, {"delay_ms", link.delay_ms}, {"jitter_ms", link.jitter_ms},
                                {"rate_bytes_per_s", link.rate_bytes_per_s}}}});
  }
  return {{"mode", "netns"}, {"prefix", prefix()}, {"delay_mechanism", host_.delayMechanism()}, {"elapsed_s", elapsed_s},
          {"robots", robots}, {"partitions", events_}};
}

}  // namespace murmur::launch
