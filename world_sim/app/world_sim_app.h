#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <spdlog/logger.h>

#include "world_sim/app/lockstep_coordinator.h"
#include "world_sim/app/robot_fleet.h"
#include "world_sim/app/world_sim_config.h"
#include "world_sim/dds/sim_bus.h"
#include "world_sim/motion/collision_checker.h"
#include "world_sim/render/camera_model.h"
#include "world_sim/render/depth_renderer.h"
#include "world_sim/scene/world.h"

namespace murmur::world_sim {

/// How a simulation run ended.
enum class RunOutcome { kCompleted, kExplored, kInterrupted, kNoRobots };

/// The simulator process: owns the clock and ground truth. Each tick it moves the robots
/// along their commands (stopping them at walls), renders and publishes their depth frames,
/// publishes the tick, and (lockstep) waits for every live robot's ack.
class WorldSimApp {
 public:
  /// Loads the world and builds the renderer and collision checker. Throws on a bad world
  /// (scene::WorldLoadError), bad start poses (std::runtime_error) or DDS failure.
  WorldSimApp(WorldSimConfig config, std::shared_ptr<spdlog::logger> log);

  /// Runs to the scenario's duration or until a stop is requested.
  RunOutcome run();
  /// Run summary (ticks, real-time factor, per-robot lockstep records and contacts, events).
  nlohmann::json summary() const;

 private:
  bool waitForTeam();
  void runTick(std::uint32_t tick, std::uint32_t total);
  bool explorationFinished(double sim_s);
  void moveRobots(double t_s, const std::vector<std::uint16_t>& live);
  void renderFrames(std::uint32_t tick, std::uint64_t stamp_ns, const std::vector<std::uint16_t>& live);
  void awaitAnnouncedCommands();
  void handleAck(const AckEvent& event, double now_s);
  void logEvents();

  WorldSimConfig config_;
  std::shared_ptr<spdlog::logger> log_;
  scene::World world_;
  render::CameraModel camera_;
  std::unique_ptr<render::DepthRenderer> renderer_;
  std::unique_ptr<motion::CollisionChecker> checker_;
  std::unique_ptr<RobotFleet> fleet_;
  SimBus bus_;
  LockstepCoordinator coordinator_;
  std::vector<std::uint16_t> depth_buffer_;
  std::map<std::uint16_t, std::uint32_t> announced_cmd_seq_;
  std::map<std::uint16_t, bool> done_;  // last ack of each robot said ACK_DONE
  double all_done_since_s_ = -1.0;      // simulated time since which every live robot is done
  double wall_start_s_ = 0.0;
  double wall_run_s_ = 0.0;
  double cpu_run_s_ = 0.0;
  double render_wall_s_ = 0.0;
  std::uint64_t frames_published_ = 0;
  std::uint32_t ticks_done_ = 0;
  std::uint64_t clock_failures_ = 0;
  std::string last_rejection_logged_;
  nlohmann::json events_ = nlohmann::json::array();  // robots joining, leaving, restarting, declared dead (contacts: the fleet)
  RunOutcome outcome_ = RunOutcome::kCompleted;
};

}  // namespace murmur::world_sim
