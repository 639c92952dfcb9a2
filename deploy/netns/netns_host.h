#pragma once

#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "deploy/netns/emulation_config.h"
#include "deploy/netns/topology.h"

namespace murmur::netns {

/// A set-up step failed: the message names the command and what it printed.
class NetnsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Byte and packet counters of one interface (from `ip -s`), as seen inside its namespace.
struct InterfaceCounters {
  std::uint64_t tx_bytes = 0;    ///< bytes sent (Ethernet frames)
  std::uint64_t tx_packets = 0;
  std::uint64_t rx_bytes = 0;
  std::uint64_t rx_packets = 0;
};

/// The namespaces of one run, made by `up()` and removed by `down()` or the destructor (also
/// after a failed `up()`). Needs root. Not thread-safe.
class NetnsHost {
 public:
  /// `delayer_path`: the murmur_link_delayer executable (needed when the user-space delayer is used).
  NetnsHost(Topology topology, EmulationConfig emulation, std::string delayer_path);
  ~NetnsHost();
  NetnsHost(const NetnsHost&) = delete;
  NetnsHost& operator=(const NetnsHost&) = delete;

  /// Why namespaces cannot be made here (not root, `ip netns` unusable), or nullopt.
  static std::optional<std::string> unavailableReason();
  /// True if the kernel has sch_netem (probed in a throw-away namespace).
  static bool netemAvailable(const std::string& probe_prefix);

  /// Creates everything and applies every robot's link; throws NetnsError (after removing
  /// what it made) when a step fails.
  void up();
  /// Stops the delayers and the processes left in the namespaces, deletes the namespaces.
  void down() noexcept;
  /// Cuts (or heals) robot `robot`'s TEAM link; throws NetnsError if nft fails.
  void partition(int robot, bool cut);
  /// Counters of a robot's TEAM interface (nullopt if unreadable).
  std::optional<InterfaceCounters> teamCounters(int robot) const { return counters(robot, Topology::kTeamInterface); }
  /// Counters of a robot's SIM interface (nullopt if unreadable).
  std::optional<InterfaceCounters> simCounters(int robot) const { return counters(robot, "sim0"); }
  /// Packets the loss rule of robot `robot` dropped (nullopt if unreadable).
  std::optional<std::uint64_t> lossDrops(int robot) const;

  const Topology& topology() const { return topology_; }
  /// "netem", "userspace" or "none": how delay is applied in this run.
  const std::string& delayMechanism() const { return delay_mechanism_; }

 private:
  void run(const Command& command);
  std::optional<InterfaceCounters> counters(int robot, const std::string& interface) const;
  void startDelayer(int robot, const LinkConfig& link);

  Topology topology_;
  EmulationConfig emulation_;
  std::string delayer_path_;
  std::string delay_mechanism_ = "none";
  std::vector<pid_t> delayers_;
  bool made_ = false;
};

/// Removes every namespace whose name starts with `prefix` (killing what runs in them);
/// returns the names removed.
std::vector<std::string> cleanupByPrefix(const std::string& prefix);

/// Names of the network namespaces that exist now.
std::vector<std::string> listNamespaces();

}  // namespace murmur::netns
