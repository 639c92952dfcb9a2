#include "robot_agent/app/robot_agent_app.h"

#include <chrono>

#include "common/util/shutdown.h"

namespace murmur::robot_agent {
namespace {

double wallNow() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

RobotAgentApp::RobotAgentApp(RobotAgentConfig config, std::uint16_t robot, std::uint16_t incarnation,
                             std::shared_ptr<spdlog::logger> log)
    : config_(std::move(config)),
      robot_(robot),
      incarnation_(incarnation),
      log_(std::move(log)),
      bus_(config_.dds, robot, incarnation) {}

AgentOutcome RobotAgentApp::run() {
  bool joined = false;
  double last_hello = -1e9;
  log_->info("robot {} incarnation {} waiting for world_sim", robot_, incarnation_);
  while (!util::Shutdown::requested()) {
    const std::optional<TickEvent> tick = bus_.nextTick(20);
    if (!tick) {
      if (!joined && wallNow() - last_hello >= config_.robot.hello_period_s) {
        bus_.sendHello();
        last_hello = wallNow();
      }
      continue;
    }
    if (!tick->includes_me) {
      // Not (or no longer) waited for: announce ourselves until world_sim lists us.
      if (joined) log_->warn("world_sim no longer lists robot {} at tick {}; saying hello again", robot_, tick->tick);
      joined = false;
      if (wallNow() - last_hello >= config_.robot.hello_period_s) {
        bus_.sendHello();
        last_hello = wallNow();
      }
      continue;
    }
    if (!joined) log_->info("joined the team clock at tick {}", tick->tick);
    joined = true;
    processTick(*tick);
    bus_.sendAck(tick->tick);
    if (tick->final_tick) {
      publishTelemetry(*tick, msg::STATE_STOPPING);
      log_->info("final tick {} processed ({} ticks in all)", tick->tick, ticks_processed_);
      return AgentOutcome::kFinished;
    }
  }
  bus_.sendBye(last_tick_);
  log_->info("stopping on request after tick {}", last_tick_);
  return AgentOutcome::kInterrupted;
}

void RobotAgentApp::processTick(const TickEvent& tick) {
  last_tick_ = tick.tick;
  ++ticks_processed_;
  const double sim_s = static_cast<double>(tick.stamp_ns) * 1e-9;
  if (sim_s - last_telemetry_s_ >= config_.robot.telemetry_period_s) publishTelemetry(tick, msg::STATE_EXPLORING);
}

void RobotAgentApp::publishTelemetry(const TickEvent& tick, msg::RobotState state) {
  last_telemetry_s_ = static_cast<double>(tick.stamp_ns) * 1e-9;
  msg::Telemetry t;
  t.robot(robot_);
  t.incarnation(incarnation_);
  t.tick(tick.tick);
  t.stamp_ns(tick.stamp_ns);
  t.state(state);
  bus_.publishTelemetry(t);
}

}  // namespace murmur::robot_agent
