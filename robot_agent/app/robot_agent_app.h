#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <spdlog/logger.h>

#include "robot_agent/app/checkpoint_file.h"
#include "robot_agent/app/full_data_node.h"
#include "robot_agent/app/mapping_node.h"
#include "robot_agent/app/planning_node.h"
#include "robot_agent/app/robot_agent_config.h"
#include "robot_agent/dds/robot_bus.h"
#include "robot_agent/sharing/digest_trace.h"

namespace murmur::robot_agent {

/// How a robot's run ended.
enum class AgentOutcome { kFinished, kInterrupted };

/// Samples the ingest limits dropped, all senders and reasons (over rate, too large, untracked, queue full).
std::uint64_t ingestDropped(const IngestReport& report);
/// Fills telemetry's ingest counters (summed over senders) from the bus's report.
void setIngestCounts(msg::Telemetry& telemetry, const IngestReport& report);

/// One robot: joins the lockstep clock, processes each tick and reports telemetry.
/// (Mapping and planning plug into `processTick`.)
class RobotAgentApp {
 public:
  /// `run_dir` receives map dumps ("" = none).
  RobotAgentApp(RobotAgentConfig config, std::uint16_t robot, std::uint16_t incarnation, std::string run_dir,
                std::shared_ptr<spdlog::logger> log);

  /// Runs until the final tick or a stop request.
  AgentOutcome run();

 private:
  /// Processes one tick; false if its depth frame never arrived.
  bool processTick(const TickEvent& tick);
  void processFrame(const SensorFrame& frame);
  void exchangeMaps();
  /// The local grid the planner reads: the GMM pipeline's, or the cut of the global grid.
  const mapping::OccupancyGrid& localGrid() const;
  void plan(std::uint32_t tick, double now_s);
  void dumpMap(const std::string& tag);
  void publishTelemetry(const TickEvent& tick, msg::RobotState state);
  /// Restores the last checkpoint of this robot id, if one is usable.
  void recover();
  void saveCheckpoint();
  /// After the final tick: keeps exchanging until nothing waits and every teammate heard
  /// recently reports this robot's store digest, or the drain timeout.
  void drain(const TickEvent& last);
  /// One log line with what the robot sent and merged (the traffic table reads it).
  void logSharingTotals();
  /// Every teammate heard within the last `window_s` wall seconds reports our digest.
  bool teamAgrees(double window_s) const;
  /// With robot.digest_trace: appends (wall time, simulated time, store count, own count, digest) when the digest changed.
  void traceDigest(const char* event);
  /// Logs what the ingest limits dropped since the last such line, at most once per ingest_log_period_s.
  void logIngestDrops(bool force);
  /// Whether world_sim listing this robot at `tick` can mean this incarnation (not a dead predecessor).
  bool listingIsMine(std::uint32_t tick) const;

  RobotAgentConfig config_;
  std::uint16_t robot_;
  std::uint16_t incarnation_;
  std::string run_dir_;
  std::shared_ptr<spdlog::logger> log_;
  RobotBus bus_;
  MappingNode mapping_;
  CheckpointFile checkpoint_file_;
  std::uint32_t checkpoints_ = 0;
  double last_checkpoint_s_ = 0.0;
  struct PeerDigest {
    std::uint64_t count = 0;
    std::uint64_t digest = 0;
    double heard_s = -1e9;
  };
  std::map<std::uint16_t, PeerDigest> peer_digests_;
  PlanningNode planning_;
  std::unique_ptr<FullDataNode> full_data_;  ///< E2/E4 only
  msg::RobotState state_ = msg::STATE_STARTING;
  double last_planning_ms_ = 0.0;
  std::uint32_t view_rejects_ = 0;
  std::uint64_t plans_failed_ = 0;
  std::string last_command_;   ///< what the last commanded plan promised (for the stall warning)
  bool stall_reported_ = false;  ///< the stall watchdog's current ball has been logged
  double last_reject_log_s_ = -1e9;
  std::uint32_t last_tick_ = 0;
  std::uint32_t first_tick_seen_ = 0;
  double last_ingest_log_s_ = -1e9;
  std::unique_ptr<sharing::DigestTrace> digest_trace_;  ///< robot.digest_trace only
  std::uint64_t ingest_dropped_logged_ = 0;  ///< dropped samples already reported in the log  ///< the first Clock tick received (0 = none yet)
  std::uint64_t ticks_processed_ = 0;
  double last_telemetry_s_ = -1e9;
  std::uint64_t frames_ = 0;
  std::uint64_t frames_missing_ = 0;
  Eigen::Vector3d position_W_ = Eigen::Vector3d::Zero();
  double yaw_rad_ = 0.0;
};

}  // namespace murmur::robot_agent
