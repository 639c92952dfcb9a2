#pragma once

#include "common/config/scenario_common.h"
#include "common/dds/dds_config.h"
#include "monitor/evaluation/evaluation_grid.h"
#include "monitor/evaluation/exploration_metrics.h"
#include "world_sim/scene/world_config.h"

namespace murmur::monitor {

/// The `monitor` section.
struct MonitorSection {
  double print_period_s = 1.0;   ///< wall seconds between table prints and CSV rows
  double window_s = 5.0;         ///< sliding window of the rates
  double drain_after_final_s = 1.5;  ///< keep listening this long after the final tick
  bool evaluate = true;              ///< build the independent evaluation grid from every depth frame
  EvaluationGrid::Config evaluation;
  ExplorationMetrics::Config metrics;

  template <class V>
  void visitFields(V& v) {
    v("print_period_s", print_period_s);
    v("window_s", window_s);
    v("drain_after_final_s", drain_after_final_s);
    v("evaluate", evaluate);
    v("evaluation", evaluation);
    v("metrics", metrics);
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
  scene::WorldConfig world;  ///< the same world as world_sim's: the evaluation grid covers its bounding box

  template <class V>
  void visitFields(V& v) {
    common.visitFields(v);
    v("dds", dds);
    v("monitor", monitor);
    v("world", world);
  }
  void validate(config::Issues& issues) const { common.validate(issues); }
};

}  // namespace murmur::monitor
