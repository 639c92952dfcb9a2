#pragma once

#include "common/config/scenario_common.h"
#include "common/dds/dds_config.h"

namespace murmur::launch {

/// The `launch` section: how the launcher runs the processes.
struct LaunchSection {
  bool monitor = true;            ///< start the monitor
  double grace_s = 15.0;          ///< after world_sim ends, wait this long for the others before SIGTERM
  double kill_after_s = 5.0;      ///< after SIGTERM, wait this long before SIGKILL

  template <class V>
  void visitFields(V& v) {
    v("monitor", monitor);
    v("grace_s", grace_s);
    v("kill_after_s", kill_after_s);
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
  void validate(config::Issues& issues) const { common.validate(issues); }
};

}  // namespace murmur::launch
