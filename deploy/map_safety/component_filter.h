#pragma once

#include <cstddef>

#include "robot_agent/mapping/gaussian_component.h"
#include "robot_agent/mapping/gmm/gmm_store.h"

namespace murmur::map_safety {

/// Which components of a saved map take part in a refill: to see what each kind contributes.
struct ComponentFilter {
  int only_robot = 0;                ///< > 0: only the components robot K made (ComponentId::robot)
  bool drop_no_return = false;       ///< leave out the no-return (free-space only) components
  double drop_thicker_than_m = 0.0;  ///< > 0: leave out surface components whose thinnest 1-sigma semi-axis exceeds this

  /// True when `component` passes every rule.
  bool keeps(const mapping::GaussianComponent& component) const;
};

/// Inserts the components of `from` that `filter` keeps into `into`; returns how many were left
/// out (by the filter, or as an id `into` already holds: maps of one team share components).
std::size_t mergeFiltered(const mapping::GmmStore& from, const ComponentFilter& filter, mapping::GmmStore& into);

}  // namespace murmur::map_safety
