#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/logger.h>

#include "robot_agent/app/checkpoint_file.h"
#include "robot_agent/app/map_backend.h"
#include "robot_agent/app/mapping_node.h"
#include "robot_agent/app/peer_digests.h"
#include "robot_agent/app/robot_agent_config.h"
#include "robot_agent/dds/robot_bus.h"
#include "robot_agent/sharing/digest_trace.h"

namespace murmur::robot_agent {

/// The Gaussian-mixture map of E1 and E3 in the robot process: MappingNode (the map and its
/// sharing), its traffic on the robot's bus (map deltas in and out, teammates' reports), its
/// checkpoint, its digest trace and its files in the run folder.
class GmmBackend : public MapBackend {
 public:
  /// Robot `robot`'s map (config with the experiment applied), on `bus` (which must outlive it);
  /// recovers the last usable checkpoint of this robot id.
  GmmBackend(const RobotAgentConfig& config, RobotBus& bus, std::uint16_t robot, std::uint16_t incarnation,
             std::string run_dir, std::shared_ptr<spdlog::logger> log);

  void onFrame(const sensor::DepthImage& image, const Eigen::Vector3d& position_W, std::uint64_t stamp_ns,
               std::uint32_t tick) override;
  std::vector<PlanningNode::TeamPlace> exchange() override;
  const mapping::OccupancyGrid& localGrid() const override { return mapping_.mapper().grid(); }
  std::vector<Eigen::Vector3d> frontiers(const PlanningNode&) override { return {}; }
  void fillTelemetry(msg::Telemetry& t, std::uint64_t view_rejects) const override;
  bool drainDone() const override;
  void mark(const char* event, std::uint32_t tick) override;
  void checkpoint() override;
  void finish(int flush_timeout_ms) override;
  void dump(const std::string& tag) override;

 private:
  void recover();
  /// One log line with what the robot sent and merged (the traffic table reads it).
  void logTotals() const;

  bool share_map_;
  int team_robots_;
  bool digest_trace_on_;
  std::string state_dir_;
  std::string run_dir_;
  std::uint16_t robot_;
  std::uint16_t incarnation_;
  std::shared_ptr<spdlog::logger> log_;
  RobotBus& bus_;
  MappingNode mapping_;
  CheckpointFile checkpoint_file_;
  std::uint32_t checkpoints_ = 0;
  PeerDigests peers_;
  std::unique_ptr<sharing::DigestTrace> digest_trace_;  ///< robot.digest_trace only
  double last_reject_log_s_ = -1e9;
};

}  // namespace murmur::robot_agent
