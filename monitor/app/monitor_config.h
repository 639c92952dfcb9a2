#pragma once

#include "common/config/scenario_common.h"
#include "common/dds/dds_config.h"

namespace murmur::monitor {

/// The `monitor` section.
struct MonitorSection {
  double print_period_s = 1.0;   ///< wall seconds between table prints and CSV rows
  double window_s = 5.0;         ///< sliding window of the rates
  double drain_after_final_s = 1.5;  ///< keep listening this long after the final tick

  template <class V>
  void visitFields(V& v) {
    v("print_period_s", print_period_s);
    v("window_s", window_s);
    v("drain_after_final_s", drain_after_final_s);
  }
  void validate(config::Issues& issues) const {
    issues.check(print_period_s > 0.0, "print_period_s", "must be > 0");
    issues.check(window_s > 0.0, "window_s", "must be > 0");
    issues.check(drain_after_final_s >= 0.0, "drain_after_final_s", "must be >= 0");
  }
};

/// The scenario sections the monitor reads.
struct MonitorConfig {
  config::ScenarioCommon common;
  dds::DdsConfig dds;
  MonitorSection monitor;

  template <class V>
  void visitFields(V& v) {
    common.visitFields(v);
    v("dds", dds);
    v("monitor", monitor);
  }
  void validate(config::Issues& issues) const { common.validate(issues); }
};

}  // namespace murmur::monitor
