#pragma once

#include "common/config/scenario_common.h"
#include "common/dds/dds_config.h"

namespace murmur::world_sim {

/// The scenario sections world_sim reads.
struct WorldSimConfig {
  config::ScenarioCommon common;
  dds::DdsConfig dds;

  template <class V>
  void visitFields(V& v) {
    common.visitFields(v);
    v("dds", dds);
  }
  void validate(config::Issues& issues) const { common.validate(issues); }
};

}  // namespace murmur::world_sim
