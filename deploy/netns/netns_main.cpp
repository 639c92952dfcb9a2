// murmur_netns: namespace test hosts by hand (docs/network.md). The launcher makes its own
// through the same library; this tool probes the kernel, holds a set-up open for
// experiments, cuts and heals a robot's TEAM link in a running set-up, and removes leftovers.
#include <filesystem>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include "common/util/shutdown.h"
#include "deploy/netns/command_runner.h"
#include "deploy/netns/netns_host.h"
#include "common/util/build_info.h"

namespace {

namespace nn = murmur::netns;

int probe() {
  const auto reason = nn::NetnsHost::unavailableReason();
  std::cout << "namespaces: " << (reason ? "unavailable: " + *reason : "available") << "\n";
  if (reason) return 1;
  std::cout << "sch_netem: " << (nn::NetnsHost::netemAvailable("murmurprobe") ? "present (delay by netem)" : "absent (delay by murmur_link_delayer)")
            << "\n";
  return 0;
}

int hold(const std::string& prefix, int robots, const nn::LinkConfig& link, const std::string& delayer) {
  nn::EmulationConfig emulation;
  emulation.mode = nn::NetworkMode::kNetns;
  emulation.link = link;
  murmur::config::Issues issues;
  emulation.validate(issues);
  link.validate(issues);
  if (!issues.empty()) {
    std::cerr << "murmur_netns: " << issues.all().front().key << ": " << issues.all().front().reason << "\n";
    return 2;
  }
  nn::NetnsHost host(nn::Topology(prefix, robots), emulation, delayer);
  murmur::util::Shutdown::installSignalHandlers();
  host.up();
  std::cout << "up: " << host.topology().hostNamespace() << " (SIM " << nn::Topology::hostSimAddress() << ", TEAM "
            << nn::Topology::hostTeamAddress() << ")";
  for (int id = 1; id <= robots; ++id)
    std::cout << ", " << host.topology().robotNamespace(id) << " (" << nn::Topology::robotSimAddress(id) << ", "
              << nn::Topology::robotTeamAddress(id) << ")";
  std::cout << "; delay by " << host.delayMechanism() << ". Ctrl-C tears down.\n" << std::flush;
  while (!murmur::util::Shutdown::sleepFor(std::chrono::milliseconds(500))) {
  }
  host.down();
  std::cout << "down\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"murmur_netns: network-namespace test hosts for murmur"};
  app.set_version_flag("--version", murmur::util::versionLine("murmur_netns"));
  app.require_subcommand(1);
  std::string prefix = "murmur";
  int robots = 3, robot = 1;
  nn::LinkConfig link;
  std::string delayer = std::filesystem::canonical("/proc/self/exe").parent_path().string() + "/murmur_link_delayer";

  CLI::App* probe_cmd = app.add_subcommand("probe", "Can namespaces be made here, and is sch_netem present?");
  CLI::App* up_cmd = app.add_subcommand("up", "Make the namespaces, hold them until Ctrl-C, then remove them");
  up_cmd->add_option("--prefix", prefix, "Namespace name prefix")->capture_default_str();
  up_cmd->add_option("--robots", robots, "Robot namespaces")->check(CLI::Range(1, 250))->capture_default_str();
  up_cmd->add_option("--loss-percent", link.loss_percent, "TEAM loss per robot, percent");
  up_cmd->add_option("--delay-ms", link.delay_ms, "TEAM one-way delay per robot");
  up_cmd->add_option("--jitter-ms", link.jitter_ms, "TEAM delay spread (+-)");
  up_cmd->add_option("--rate-bytes-per-s", link.rate_bytes_per_s, "TEAM rate cap per robot (0 = none)");
  up_cmd->add_option("--delayer", delayer, "murmur_link_delayer executable")->capture_default_str();
  CLI::App* cut_cmd = app.add_subcommand("partition", "Cut a robot's TEAM link in a running set-up");
  CLI::App* heal_cmd = app.add_subcommand("heal", "Restore a robot's TEAM link");
  for (CLI::App* cmd : {cut_cmd, heal_cmd}) {
    cmd->add_option("--prefix", prefix, "Namespace name prefix of the run (the launcher prints it)")->required();
    cmd->add_option("--robot", robot, "Robot id")->required()->check(CLI::Range(1, 250));
  }
  CLI::App* clean_cmd = app.add_subcommand("cleanup", "Remove every namespace whose name starts with the prefix");
  clean_cmd->add_option("--prefix", prefix, "Namespace name prefix")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    if (probe_cmd->parsed()) return probe();
    if ((up_cmd->parsed() || cut_cmd->parsed() || heal_cmd->parsed()) && !nn::validPrefix(prefix)) {
      std::cerr << "murmur_netns: --prefix must be 1..12 of a-z, 0-9, starting with a letter\n";
      return 2;
    }
    if (up_cmd->parsed()) return hold(prefix, robots, link, delayer);
    if (cut_cmd->parsed() || heal_cmd->parsed()) {
      // Stateless: the nft chains live in the robot's namespace; robots = the id suffices.
      const nn::Topology topology(prefix, robot);
      for (const nn::Command& c : topology.partitionCommands(robot, cut_cmd->parsed())) {
        const nn::CommandResult r = nn::runCommand(c.argv);
        if (!r.ok()) {
          std::cerr << "murmur_netns: " << nn::describeCommand(c.argv) << " failed: " << r.output;
          return 1;
        }
      }
      std::cout << (cut_cmd->parsed() ? "partitioned " : "healed ") << topology.robotNamespace(robot) << "\n";
      return 0;
    }
    const std::vector<std::string> removed = nn::cleanupByPrefix(prefix);
    std::cout << "removed " << removed.size() << " namespaces";
    for (const std::string& ns : removed) std::cout << " " << ns;
    std::cout << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "murmur_netns: " << e.what() << "\n";
    return 1;
  }
}
