#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <spdlog/logger.h>

#include "idl/telemetry.h"
#include "robot_agent/app/map_backend.h"
#include "robot_agent/app/peer_digests.h"
#include "robot_agent/app/planning_node.h"
#include "robot_agent/app/robot_agent_config.h"
#include "robot_agent/app/team_frontiers.h"
#include "robot_agent/dds/point_bus.h"
#include "robot_agent/dds/robot_bus.h"
#include "robot_agent/fulldata/full_data_mapper.h"

namespace murmur::robot_agent {

/// Baselines E2/E4 in the robot process (Sec. VI): the full-data mapper, the PointDelta bus it
/// shares novel points on and, in E4, the team map's frontiers for the planner. A thin
/// adapter: the mapping is fulldata::FullDataMapper's. It keeps no Gaussian mixture: its map
/// digest is the empty store's, and it writes no checkpoint and no mixture files.
class FullDataNode : public MapBackend {
 public:
  /// The E2/E4 parts of robot `robot`'s process (config with the experiment applied), sharing
  /// points on the TEAM participant of `bus` (which must outlive the node).
  FullDataNode(const RobotAgentConfig& config, RobotBus& bus, std::uint16_t robot, std::uint16_t incarnation,
               std::string run_dir, std::shared_ptr<spdlog::logger> log);

  /// Integrates one own depth image; queues its novel points.
  void onFrame(const sensor::DepthImage& image, const Eigen::Vector3d& position_W, std::uint64_t stamp_ns,
               std::uint32_t tick) override;
  /// Integrates the teammates' point batches and publishes the own ones due now.
  std::vector<PlanningNode::TeamPlace> exchange() override;
  /// The local grid the planner reads (the cut of the global grid).
  const mapping::OccupancyGrid& localGrid() const override { return mapper_.localGrid(); }
  /// E4: the team map's frontier centroids, `planner`'s settled cells counting as known; empty
  /// in E2 and while `planner` searches (the search has its list).
  std::vector<Eigen::Vector3d> frontiers(const PlanningNode& planner) override;
  /// The point pipeline's counters in the GMM pipeline's places.
  void fillTelemetry(msg::Telemetry& t, std::uint64_t view_rejects) const override;
  /// No own point batch waits and the teammates heard report the empty store too.
  bool drainDone() const override;
  void mark(const char*, std::uint32_t) override {}
  void checkpoint() override {}
  /// Waits (bounded; 0: not at all) for the teammates' acknowledgements, then logs what the
  /// global grid received and writes `<run_dir>/fulldata/robot_K.json` (no file when run_dir is empty).
  void finish(int flush_timeout_ms) override;
  void dump(const std::string&) override {}

 private:
  std::uint16_t robot_;
  std::uint16_t incarnation_;
  std::string run_dir_;
  std::shared_ptr<spdlog::logger> log_;
  RobotBus& robot_bus_;
  fulldata::FullDataMapper mapper_;
  PointBus bus_;
  std::unique_ptr<TeamFrontiers> frontiers_;  ///< E4 only
  PeerDigests peers_;
  double last_reject_log_s_ = -1e9;
};

}  // namespace murmur::robot_agent
