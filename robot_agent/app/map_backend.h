#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/sensor/depth_image.h"
#include "idl/telemetry.h"
#include "robot_agent/app/planning_node.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"

namespace murmur::robot_agent {

/// What a robot's map does in the lockstep loop, whichever map it keeps: the Gaussian-mixture
/// pipeline that shares components (E1, E3: GmmBackend) or the full-data baseline that shares
/// points into a global grid (E2, E4: FullDataNode). RobotAgentApp calls these and nothing else
/// of the map; each implementation owns its map, its traffic on the bus and its files.
class MapBackend {
 public:
  virtual ~MapBackend() = default;

  /// Maps one own depth image (the body at position_W).
  virtual void onFrame(const sensor::DepthImage& image, const Eigen::Vector3d& position_W, std::uint64_t stamp_ns,
                       std::uint32_t tick) = 0;
  /// Takes what teammates sent and publishes what is due now; returns the places teammates'
  /// sensors were (for the planner's roadmap).
  virtual std::vector<PlanningNode::TeamPlace> exchange() = 0;
  /// The local grid the planner reads.
  virtual const mapping::OccupancyGrid& localGrid() const = 0;
  /// The team map's frontiers for a search starting now (E4); empty otherwise.
  virtual std::vector<Eigen::Vector3d> frontiers(const PlanningNode& planner) = 0;
  /// Fills the map's fields of telemetry; `view_rejects` are the view library's refused records.
  virtual void fillTelemetry(msg::Telemetry& t, std::uint64_t view_rejects) const = 0;
  /// After the final tick: nothing of this robot waits to be sent and every teammate's latest
  /// drain report carries this robot's map digest (PeerDigests).
  virtual bool drainDone() const = 0;
  /// A moment of the run for the digest trace ("start", "change", "final_tick", "drained").
  virtual void mark(const char* event, std::uint32_t tick) = 0;
  /// Saves what a restart of this robot recovers (periodically and at the end).
  virtual void checkpoint() = 0;
  /// At the end of the run: waits (bounded) until teammates acknowledged what was sent, writes
  /// the run folder's map files and reports, and logs the totals.
  virtual void finish(int flush_timeout_ms) = 0;
  /// Writes the map under the run folder with `tag` (a dump request).
  virtual void dump(const std::string& tag) = 0;
};

}  // namespace murmur::robot_agent
