#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <spdlog/logger.h>

#include "world_sim/app/lockstep_coordinator.h"
#include "world_sim/app/world_sim_config.h"
#include "world_sim/dds/sim_bus.h"

namespace murmur::world_sim {

/// How a simulation run ended.
enum class RunOutcome { kCompleted, kInterrupted, kNoRobots };

/// The simulator process: owns the clock and drives the team tick by tick (lockstep or
/// free-running), declares silent robots dead, and reports the run.
class WorldSimApp {
 public:
  WorldSimApp(WorldSimConfig config, std::shared_ptr<spdlog::logger> log);

  /// Runs to the scenario's duration or until a stop is requested.
  RunOutcome run();
  /// Run summary (ticks, real-time factor, per-robot lockstep records).
  nlohmann::json summary() const;

 private:
  bool waitForTeam();
  void runTick(std::uint32_t tick, std::uint32_t total);
  void handleAck(const AckEvent& event, double now_s);
  void logEvents();
  double wallNow() const;

  WorldSimConfig config_;
  std::shared_ptr<spdlog::logger> log_;
  SimBus bus_;
  LockstepCoordinator coordinator_;
  double wall_start_s_ = 0.0;
  double wall_run_s_ = 0.0;
  std::uint32_t ticks_done_ = 0;
  std::uint64_t clock_failures_ = 0;
  nlohmann::json events_ = nlohmann::json::array();
  RunOutcome outcome_ = RunOutcome::kCompleted;
};

}  // namespace murmur::world_sim
