#include "deploy/netns/netns_host.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "deploy/netns/command_runner.h"

namespace murmur::netns {
namespace {

std::vector<pid_t> pidsIn(const std::string& ns) {
  std::vector<pid_t> pids;
  std::istringstream in(runCommand({"ip", "netns", "pids", ns}).output);
  for (long pid; in >> pid;) pids.push_back(static_cast<pid_t>(pid));
  return pids;
}

bool waitExit(pid_t pid, int timeout_ms) {
  for (int waited = 0; waited <= timeout_ms; waited += 10) {
    if (waitpid(pid, nullptr, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

void killNamespace(const std::string& ns) {
  // Processes we did not start (a crashed launcher's children) are not our children: signal
  // and give them a moment; the namespace disappears with its last process anyway.
  for (int round = 0; round < 3; ++round) {
    const std::vector<pid_t> pids = pidsIn(ns);
    if (pids.empty()) break;
    for (pid_t pid : pids) kill(pid, round == 0 ? SIGTERM : SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(round == 0 ? 300 : 100));
  }
  runCommand({"ip", "netns", "del", ns});
}

}  // namespace

std::vector<std::string> listNamespaces() {
  std::vector<std::string> names;
  std::istringstream in(runCommand({"ip", "netns", "list"}).output);
  for (std::string line; std::getline(in, line);) {
    const std::string name = line.substr(0, line.find(' '));
    if (!name.empty()) names.push_back(name);
  }
  return names;
}

std::vector<std::string> cleanupByPrefix(const std::string& prefix) {
  std::vector<std::string> removed;
  if (prefix.empty()) return removed;
  for (const std::string& ns : listNamespaces()) {
    if (ns.rfind(prefix, 0) != 0) continue;
    killNamespace(ns);
    removed.push_back(ns);
  }
  return removed;
}

std::optional<std::string> NetnsHost::unavailableReason() {
  if (geteuid() != 0) return "network namespaces need root (running as uid " + std::to_string(geteuid()) + ")";
  const std::string probe = "murmurprobe" + std::to_string(getpid());
  const CommandResult add = runCommand({"ip", "netns", "add", probe});
  if (!add.ok()) return "`ip netns add` failed: " + add.output;
  runCommand({"ip", "netns", "del", probe});
  return std::nullopt;
}

bool NetnsHost::netemAvailable(const std::string& probe_prefix) {
  const std::string probe = probe_prefix + "-netem";
  if (!runCommand({"ip", "netns", "add", probe}).ok()) return false;
  const bool ok = runCommand({"ip", "netns", "exec", probe, "tc", "qdisc", "add", "dev", "lo", "root", "netem", "delay", "1ms"}).ok();
  runCommand({"ip", "netns", "del", probe});
  return ok;
}

NetnsHost::NetnsHost(Topology topology, EmulationConfig emulation, std::string delayer_path)
    : topology_(std::move(topology)), emulation_(std::move(emulation)), delayer_path_(std::move(delayer_path)) {}

NetnsHost::~NetnsHost() { down(); }

void NetnsHost::run(const Command& command) {
  const CommandResult result = runCommand(command.argv);
  if (!result.ok() && !command.may_fail)
    throw NetnsError("`" + describeCommand(command.argv) + "` failed (exit " + std::to_string(result.exit_code) + "): " + result.output);
}

void NetnsHost::up() {
  if (const auto reason = unavailableReason()) throw NetnsError(*reason);
  for (const std::string& ns : topology_.namespaces())
    for (const std::string& existing : listNamespaces())
      if (existing == ns) throw NetnsError("namespace " + ns + " already exists (a previous run's leftover? deploy/netns/cleanup " + topology_.prefix() + ")");
  bool any_delay = false;
  for (int id = 1; id <= topology_.robots(); ++id) any_delay = any_delay || emulation_.linkOf(id).delays();
  bool use_netem = false;
  if (any_delay) {
    const bool has_netem = emulation_.delay_mechanism != DelayMechanism::kUserspace && netemAvailable(topology_.prefix());
    if (emulation_.delay_mechanism == DelayMechanism::kNetem && !has_netem)
      throw NetnsError("delay_mechanism netem: this kernel has no sch_netem (use auto or userspace)");
    use_netem = has_netem;
    delay_mechanism_ = use_netem ? "netem" : "userspace";
  }
  std::vector<int> tap_robots;
  if (!use_netem)
    for (int id = 1; id <= topology_.robots(); ++id)
      if (emulation_.linkOf(id).delays()) tap_robots.push_back(id);
  made_ = true;
  try {
    for (const Command& c : topology_.setupCommands(tap_robots)) run(c);
    for (int id = 1; id <= topology_.robots(); ++id) {
      const LinkConfig& link = emulation_.linkOf(id);
      for (const Command& c : topology_.impairCommands(id, link, use_netem, emulation_.rate_queue_ms)) run(c);
      if (!use_netem && link.delays()) startDelayer(id, link);
    }
  } catch (...) {
    down();
    throw;
  }
}

void NetnsHost::startDelayer(int robot, const LinkConfig& link) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw NetnsError("pipe failed");
  const std::vector<std::string> argv = Topology::inNamespace(
      topology_.robotNamespace(robot),
      {delayer_path_, "--tap", Topology::kTeamInterface, "--wire", Topology::kTeamWire, "--delay-ms", std::to_string(link.delay_ms),
       "--jitter-ms", std::to_string(link.jitter_ms), "--seed", std::to_string(robot)});
  const pid_t pid = fork();
  if (pid < 0) throw NetnsError("fork failed");
  if (pid == 0) {
    setpgid(0, 0);  // a Ctrl-C at the terminal must not cut the link before the robots stop
    dup2(fds[1], STDOUT_FILENO);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  close(fds[1]);
  delayers_.push_back(pid);
  // The delayer prints "ready" once it holds the tap: before that the link is down.
  pollfd p{fds[0], POLLIN, 0};
  char buffer[64] = {};
  const bool ready = poll(&p, 1, 5000) == 1 && read(fds[0], buffer, sizeof buffer - 1) > 0 && std::strncmp(buffer, "ready", 5) == 0;
  close(fds[0]);
  if (!ready) throw NetnsError("murmur_link_delayer for robot " + std::to_string(robot) + " did not start (" + describeCommand(argv) + ")");
}

void NetnsHost::down() noexcept {
  for (pid_t pid : delayers_) {
    kill(pid, SIGTERM);
    if (!waitExit(pid, 1000)) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
  delayers_.clear();
  if (!made_) return;
  made_ = false;
  for (const std::string& ns : topology_.namespaces()) killNamespace(ns);
}

void NetnsHost::partition(int robot, bool cut) {
  for (const Command& c : topology_.partitionCommands(robot, cut)) run(c);
}

std::optional<InterfaceCounters> NetnsHost::counters(int robot, const std::string& interface) const {
  const CommandResult r = runCommand({"ip", "-n", topology_.robotNamespace(robot), "-s", "-j", "link", "show", interface});
  if (!r.ok()) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(r.output);
    const nlohmann::json& stats = j.at(0).at("stats64");
    return InterfaceCounters{stats.at("tx").at("bytes").get<std::uint64_t>(), stats.at("tx").at("packets").get<std::uint64_t>(),
                             stats.at("rx").at("bytes").get<std::uint64_t>(), stats.at("rx").at("packets").get<std::uint64_t>()};
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

std::optional<std::uint64_t> NetnsHost::lossDrops(int robot) const {
  const CommandResult r = runCommand(Topology::inNamespace(topology_.robotNamespace(robot), {"nft", "-j", "list", "chain", "inet", "murmur", "egress"}));
  if (!r.ok()) return std::nullopt;
  try {
    std::uint64_t packets = 0;
    const nlohmann::json doc = nlohmann::json::parse(r.output);  // named: the loop below must not outlive it
    for (const nlohmann::json& item : doc.at("nftables")) {
      if (!item.contains("rule")) continue;
      for (const nlohmann::json& expr : item["rule"].at("expr"))
        if (expr.contains("counter")) packets += expr["counter"].at("packets").get<std::uint64_t>();
    }
    return packets;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

}  // namespace murmur::netns
