#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "deploy/launcher/process_supervisor.h"
#include "deploy/netns/netns_host.h"

namespace murmur::launch {

/// The launcher's side of a namespace run (launch.network.mode: netns): makes the
/// namespaces, places each process in its own with the namespace's DDS addresses, applies
/// the scheduled partitions, samples the TEAM counters and removes everything at the end.
class NetnsSession {
 public:
  /// `prefix` must satisfy netns::validPrefix; `bin_dir` holds murmur_link_delayer.
  NetnsSession(const netns::EmulationConfig& emulation, int robots, const std::string& prefix, const std::string& bin_dir);
  ~NetnsSession();
  NetnsSession(const NetnsSession&) = delete;
  NetnsSession& operator=(const NetnsSession&) = delete;

  /// Makes the namespaces; throws netns::NetnsError with a clear message.
  void up();
  /// Runs `spec` inside robot `robot`'s namespace (0: the host namespace of world_sim and
  /// the monitor) with DDS bound to that namespace's addresses and, unless
  /// launch.network.secure is false, DDS-Security on TEAM with the team's PKI (made by
  /// deploy/security/make-certs on the first call). Throws netns::NetnsError if the PKI
  /// cannot be made.
  void place(ProcessSpec& spec, int robot);
  /// Applies scheduled partitions and heals due at `elapsed_s` (wall seconds since the
  /// processes started) and samples the counters once a second.
  void update(double elapsed_s);
  /// Cuts or heals a robot's link now (also from the control file); false if it failed.
  bool partition(int robot, bool cut, double elapsed_s);
  /// Creates the control FIFO at `path`: lines "partition N" / "heal N" written to it act now.
  void openControl(const std::string& path);
  /// Per-robot TEAM traffic, drops and the partition log, for network.json.
  nlohmann::json report(double elapsed_s) const;
  /// Removes the namespaces (also done by the destructor).
  void down() { host_.down(); }
  const std::string& prefix() const { return host_.topology().prefix(); }
  /// True once up() succeeded.
  bool isUp() const { return up_; }

 private:
  struct Sample {
    double elapsed_s;
    std::vector<netns::InterfaceCounters> team;  ///< index robot - 1
  };

  void pollControl(double elapsed_s);
  /// The PKI folder for the run of `argv` (its --run-dir and --scenario), made once.
  const std::string& ensurePki(const std::vector<std::string>& argv);

  netns::EmulationConfig emulation_;
  int robots_;
  std::string bin_dir_;
  std::string pki_dir_;  ///< "" until ensurePki succeeded
  netns::NetnsHost host_;
  std::vector<bool> cut_;           ///< index robot - 1
  std::vector<bool> window_done_;   ///< per scheduled partition: healed
  std::vector<bool> window_started_;
  std::vector<Sample> samples_;
  nlohmann::json events_ = nlohmann::json::array();
  bool up_ = false;
  int control_fd_ = -1;
  std::string control_path_;
  std::string control_pending_;
};

}  // namespace murmur::launch
