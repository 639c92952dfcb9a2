#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <spdlog/logger.h>

#include "idl/telemetry.h"
#include "robot_agent/app/planning_node.h"
#include "robot_agent/app/robot_agent_config.h"
#include "robot_agent/app/team_frontiers.h"
#include "robot_agent/dds/point_bus.h"
#include "robot_agent/fulldata/full_data_mapper.h"

namespace murmur::robot_agent {

/// Baselines E2/E4 in the robot process (Sec. VI): the full-data mapper, the PointDelta bus it
/// shares novel points on and, in E4, the team map's frontiers for the planner. A thin
/// adapter: the mapping is fulldata::FullDataMapper's.
class FullDataNode {
 public:
  /// The E2/E4 parts of robot `robot`'s process (config with the experiment applied), sharing
  /// points on the robot's TEAM participant `team` (which must outlive the node).
  FullDataNode(const RobotAgentConfig& config, dds::DdsNode& team, std::uint16_t robot, std::uint16_t incarnation,
               std::shared_ptr<spdlog::logger> log);

  /// Integrates one own depth image; queues its novel points.
  void onFrame(const sensor::DepthImage& image, const Eigen::Vector3d& position_W, std::uint64_t stamp_ns,
               std::uint32_t tick);
  /// Integrates the teammates' point batches and publishes the own ones due now.
  std::vector<PlanningNode::TeamPlace> exchange();
  /// True when no own point batch waits to be sent.
  bool allSent() const { return mapper_.outbox().empty(); }
  /// Waits (bounded) until the teammates acknowledged what was sent.
  void flush(int timeout_ms) { bus_.flush(timeout_ms); }
  /// The local grid the planner reads (the cut of the global grid).
  const mapping::OccupancyGrid& localGrid() const { return mapper_.localGrid(); }
  /// E4: the team map's frontier centroids, `planner`'s settled cells counting as known; empty
  /// in E2 and while `planner` searches (the search has its list).
  std::vector<Eigen::Vector3d> frontiers(const PlanningNode& planner) const;
  /// The point pipeline's counters in the GMM pipeline's places; `rejected_elsewhere` is
  /// added to its own rejects.
  void fillTelemetry(msg::Telemetry& t, std::uint64_t rejected_elsewhere) const;
  /// Logs what the global grid received and writes `<run_dir>/fulldata/robot_K.json` (no file
  /// when run_dir is empty).
  void report(const std::string& run_dir) const;

 private:
  std::uint16_t robot_;
  std::shared_ptr<spdlog::logger> log_;
  fulldata::FullDataMapper mapper_;
  PointBus bus_;
  std::unique_ptr<TeamFrontiers> frontiers_;  ///< E4 only
  double last_reject_log_s_ = -1e9;
};

}  // namespace murmur::robot_agent
