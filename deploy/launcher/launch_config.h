#pragma once

#include "common/config/scenario_common.h"
#include "common/dds/dds_config.h"
#include "deploy/netns/emulation_config.h"

namespace murmur::launch {

/// The `launch` section: how the launcher runs the processes.
struct LaunchSection {
  bool monitor = true;            ///< start the monitor
  double grace_s = 30.0;          ///< after world_sim ends, wait this long for the others before SIGTERM (the monitor's screenshot and plots take 10-20 s on a loaded machine)
  double kill_after_s = 5.0;      ///< after SIGTERM, wait this long before SIGKILL
  netns::EmulationConfig network; ///< host network, or namespaces with impaired TEAM links (docs/network.md)

  template <class V>
  void visitFields(V& v) {
    v("monitor", monitor);
    v("grace_s", grace_s);
    v("kill_after_s", kill_after_s);
    v("network", network);
  }
  void validate(config::Issues& issues) const {
    issues.check(grace_s >= 0.0, "grace_s", "must be >= 0");
    issues.check(kill_after_s >= 0.0, "kill_after_s", "must be >= 0");
  }
};

/// The scenario sections the launcher reads (each process validates its own in full).
struct LaunchConfig {
  config::ScenarioCommon common;
  dds::DdsConfig dds;
  LaunchSection launch;

  template <class V>
  void visitFields(V& v) {
    common.visitFields(v);
    v("dds", dds);
    v("launch", launch);
  }
  void validate(config::Issues& issues) const {
    common.validate(issues);
    if (launch.network.mode != netns::NetworkMode::kNetns) return;
    issues.check(common.team.robots <= 250, "launch.network.mode", "netns supports at most 250 robots");
    for (std::size_t i = 0; i < launch.network.links.size(); ++i)
      issues.check(launch.network.links[i].robot <= common.team.robots, "launch.network.links[" + std::to_string(i) + "].robot",
                   "no such robot in team.robots");
    for (std::size_t i = 0; i < launch.network.partitions.size(); ++i)
      issues.check(launch.network.partitions[i].robot <= common.team.robots, "launch.network.partitions[" + std::to_string(i) + "].robot",
                   "no such robot in team.robots");
  }
};

}  // namespace murmur::launch
