#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>

#include "common/config/config_issues.h"

namespace murmur::config {

/// The team: robot ids are 1..robots.
struct TeamConfig {
  int robots = 3;  ///< number of robots

  template <class V>
  void visitFields(V& v) {
    v("robots", robots);
  }
  void validate(Issues& issues) const {
    issues.check(robots >= 1 && robots <= 1000, "robots", "must be in 1..1000, got " + std::to_string(robots));
  }
};

/// How world_sim advances simulated time.
enum class ClockMode { kLockstep, kFreeRunning };

constexpr std::array<std::pair<ClockMode, const char*>, 2> enumNames(ClockMode) {
  return {{{ClockMode::kLockstep, "lockstep"}, {ClockMode::kFreeRunning, "free_running"}}};
}

/// Simulation clock (docs/architecture.md): lockstep by default, free-running for demos.
struct ClockConfig {
  ClockMode mode = ClockMode::kLockstep;
  double tick_period_s = 0.1;         ///< simulated seconds per tick
  double max_real_time_factor = 0.0;  ///< lockstep: never run faster than this (0 = as fast as possible)
  double real_time_factor = 1.0;      ///< free-running: simulated seconds per wall second
  double ack_timeout_s = 10.0;        ///< lockstep: wall seconds without an ack before a robot is declared dead
  double startup_timeout_s = 60.0;    ///< wall seconds to wait for every robot's hello before starting

  template <class V>
  void visitFields(V& v) {
    v("mode", mode);
    v("tick_period_s", tick_period_s);
    v("max_real_time_factor", max_real_time_factor);
    v("real_time_factor", real_time_factor);
    v("ack_timeout_s", ack_timeout_s);
    v("startup_timeout_s", startup_timeout_s);
  }
  void validate(Issues& issues) const {
    issues.check(tick_period_s > 0.0 && tick_period_s <= 10.0, "tick_period_s", "must be in (0, 10], got " + std::to_string(tick_period_s));
    issues.check(max_real_time_factor >= 0.0, "max_real_time_factor", "must be >= 0, got " + std::to_string(max_real_time_factor));
    issues.check(real_time_factor > 0.0, "real_time_factor", "must be > 0, got " + std::to_string(real_time_factor));
    issues.check(ack_timeout_s > 0.0, "ack_timeout_s", "must be > 0, got " + std::to_string(ack_timeout_s));
    issues.check(startup_timeout_s > 0.0, "startup_timeout_s", "must be > 0, got " + std::to_string(startup_timeout_s));
  }
};

/// The sections every process reads.
struct ScenarioCommon {
  std::string name = "default";  ///< the scenario's name (run folders and summaries carry it)
  std::string description;       ///< one line for people
  double duration_s = 30.0;  ///< simulated seconds
  TeamConfig team;
  ClockConfig clock;

  template <class V>
  void visitFields(V& v) {
    v("name", name);
    v("description", description);
    v("duration_s", duration_s);
    v("team", team);
    v("clock", clock);
  }
  void validate(Issues& issues) const {
    issues.check(!name.empty(), "name", "must not be empty");
    issues.check(duration_s > 0.0, "duration_s", "must be > 0, got " + std::to_string(duration_s));
  }
  /// Number of ticks of the run.
  std::uint32_t ticks() const { return static_cast<std::uint32_t>(duration_s / clock.tick_period_s + 0.5); }
};

}  // namespace murmur::config
