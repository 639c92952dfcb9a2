#pragma once

#include <string>
#include <vector>

#include "deploy/netns/emulation_config.h"

namespace murmur::netns {

/// One command: argv[0] is looked up on PATH; no shell.
struct Command {
  std::vector<std::string> argv;
  bool may_fail = false;  ///< a failure is not an error (clean-up of what may not exist)
};

/// Names and addresses of a namespace run (docs/network.md). Namespaces are
/// "<prefix>-host" (world_sim, monitor, both bridges) and "<prefix>-r<id>" per robot. SIM is
/// 10.77.1.0/24 and TEAM 10.77.2.0/24: robot i is .i, the host namespace .254. The addresses
/// exist only inside these namespaces, so runs with different prefixes never meet.
class Topology {
 public:
  /// Robot ids are 1..robots (1..250); `prefix` must satisfy validPrefix().
  Topology(std::string prefix, int robots);

  const std::string& prefix() const { return prefix_; }
  int robots() const { return robots_; }
  std::string hostNamespace() const;
  std::string robotNamespace(int robot) const;
  /// Every namespace of the run, robots first, the host namespace last.
  std::vector<std::string> namespaces() const;

  static std::string hostSimAddress() { return "10.77.1.254"; }
  static std::string hostTeamAddress() { return "10.77.2.254"; }
  static std::string robotSimAddress(int robot);
  static std::string robotTeamAddress(int robot);
  /// Every TEAM address (robots, then the host namespace): the TEAM initial peers.
  std::vector<std::string> teamAddresses() const;
  /// Every SIM address (robots, then the host namespace).
  std::vector<std::string> simAddresses() const;

  /// The robot's TEAM interface (a veth end, or a tap when the user-space delayer runs).
  static constexpr const char* kTeamInterface = "team0";
  /// The veth end the user-space delayer forwards the tap's frames to.
  static constexpr const char* kTeamWire = "teamw";

  /// Commands that create the namespaces, bridges and veth pairs (the robot's TEAM interface
  /// is a tap for robots in `tap_robots`, to be driven by murmur_link_delayer).
  std::vector<Command> setupCommands(const std::vector<int>& tap_robots) const;
  /// Commands that apply a robot's link impairment: nftables loss, tbf rate cap and (when
  /// `use_netem`) netem delay; the user-space delay is a process, not a command.
  std::vector<Command> impairCommands(int robot, const LinkConfig& link, bool use_netem, double rate_queue_ms) const;
  /// Commands that cut (`cut`) or restore a robot's TEAM link in both directions.
  std::vector<Command> partitionCommands(int robot, bool cut) const;
  /// argv run inside namespace `ns`.
  static std::vector<std::string> inNamespace(const std::string& ns, const std::vector<std::string>& argv);

 private:
  std::string prefix_;
  int robots_;
};

/// Token bucket depth for a rate: at least two full frames, else 20 ms of traffic.
std::int64_t tbfBurstBytes(std::int64_t rate_bytes_per_s);

}  // namespace murmur::netns
