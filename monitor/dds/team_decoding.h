#pragma once

#include <cstdint>
#include <vector>

#include "idl/map_delta.h"
#include "idl/telemetry.h"
#include "idl/view_delta.h"
#include "monitor/team/robot_tracker.h"
#include "monitor/team/team_map_view.h"

namespace murmur::monitor {

/// The views a ViewDelta adds or re-evaluates and the ids it removes.
struct ViewChanges {
  std::vector<ViewMarker> upsert;
  std::vector<std::uint64_t> removed;
};

/// An overheard MapDelta's CDR size split exactly into its two kinds (docs/monitor.md, "Map
/// deltas: components and supports"): with components and support batches, supports = the
/// `support_batches` member (its alignment, length and batches) and components = the rest
/// (encapsulation, header, origins, `added`); with components only, all of it is components;
/// without components, all of it is supports. components + supports = total.
struct MapDeltaBytes {
  std::uint32_t total = 0;       ///< CDR size including the 4-byte encapsulation (what the reader reports)
  std::uint32_t components = 0;
  std::uint32_t supports = 0;
};

/// The split of one MapDelta, computed from its fields with Fast CDR's alignment rules. Never throws.
MapDeltaBytes mapDeltaBytes(const msg::MapDelta& delta);
/// The components of an overheard MapDelta, decoded straight from the wire fields (mean from
/// its sensor origin, covariance L L^T); records with a bad origin index or non-finite values
/// are skipped. Never throws.
std::vector<MapEllipse> ellipsesOf(const msg::MapDelta& delta);
/// The view changes of an overheard ViewDelta (non-finite views skipped). Never throws.
ViewChanges viewChangesOf(const msg::ViewDelta& delta);
/// A telemetry sample as plain values.
RobotStatus statusOf(const msg::Telemetry& telemetry);

}  // namespace murmur::monitor
