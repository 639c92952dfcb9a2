#pragma once

#include "common/config/scenario_common.h"
#include "world_sim/scene/world_config.h"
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

/// The keys of the robots' `planning` section the launcher reads (the robots check the rest):
/// without a geofence the launcher gives the world's bounds as one.
struct PlanningFenceKeys {
  static constexpr bool kPartOfSection = true;
  Eigen::Vector3d geofence_min_m{1.0, 1.0, 1.0};  ///< min > max on every axis (the default): no fence
  Eigen::Vector3d geofence_max_m{-1.0, -1.0, -1.0};

  template <class V>
  void visitFields(V& v) {
    v("geofence_min_m", geofence_min_m);
    v("geofence_max_m", geofence_max_m);
  }
  /// True when a fence is set (the robots' rule: min <= max on every axis).
  bool hasGeofence() const { return (geofence_min_m.array() <= geofence_max_m.array()).all(); }
};

/// The scenario sections the launcher reads (each process validates its own in full).
struct LaunchConfig {
  config::ScenarioCommon common;
  dds::DdsConfig dds;
  LaunchSection launch;
  scene::WorldConfig world;    ///< world_sim's world: its bounds are the default geofence
  PlanningFenceKeys planning;  ///< the scenario's geofence, if any

  template <class V>
  void visitFields(V& v) {
    common.visitFields(v);
    v("dds", dds);
    v("launch", launch);
    v("world", world);
    v("planning", planning);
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
