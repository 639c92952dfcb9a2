#include "robot_agent/app/robot_agent_app.h"

#include <chrono>
#include <cmath>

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
    const bool frame_ok = processTick(*tick);
    if (frame_ok) bus_.sendAck(tick->tick);
    else bus_.sendFrameMissing(tick->tick);
    if (tick->final_tick) {
      publishTelemetry(*tick, msg::STATE_STOPPING);
      bus_.flush(2000);
      log_->info("final tick {} processed ({} ticks, {} frames, {} frames missing)", tick->tick, ticks_processed_, frames_,
                 frames_missing_);
      return AgentOutcome::kFinished;
    }
  }
  bus_.sendBye(last_tick_);
  bus_.flush(1000);
  log_->info("stopping on request after tick {}", last_tick_);
  return AgentOutcome::kInterrupted;
}

bool RobotAgentApp::processTick(const TickEvent& tick) {
  last_tick_ = tick.tick;
  ++ticks_processed_;
  bool frame_ok = true;
  if (tick.camera_tick) {
    const int wait_ms = static_cast<int>(config_.robot.frame_wait_s * 1000.0);
    if (std::optional<SensorFrame> frame = bus_.frameFor(tick.tick, wait_ms)) {
      processFrame(*frame);
    } else {
      ++frames_missing_;
      frame_ok = false;
      log_->warn("no depth frame for camera tick {} within {:.1f} s", tick.tick, config_.robot.frame_wait_s);
    }
  }
  const double sim_s = static_cast<double>(tick.stamp_ns) * 1e-9;
  if (sim_s - last_telemetry_s_ >= config_.robot.telemetry_period_s) publishTelemetry(tick, msg::STATE_EXPLORING);
  return frame_ok;
}

void RobotAgentApp::processFrame(const SensorFrame& frame) {
  ++frames_;
  raw_depth_bytes_ += frame.depth_mm.size() * sizeof(std::uint16_t);
  position_W_ = frame.T_W_B.translation();
  yaw_rad_ = std::atan2(frame.T_W_B.linear()(1, 0), frame.T_W_B.linear()(0, 0));
}

void RobotAgentApp::publishTelemetry(const TickEvent& tick, msg::RobotState state) {
  last_telemetry_s_ = static_cast<double>(tick.stamp_ns) * 1e-9;
  msg::Telemetry t;
  t.robot(robot_);
  t.incarnation(incarnation_);
  t.tick(tick.tick);
  t.stamp_ns(tick.stamp_ns);
  t.state(state);
  t.x_m(static_cast<float>(position_W_.x()));
  t.y_m(static_cast<float>(position_W_.y()));
  t.z_m(static_cast<float>(position_W_.z()));
  t.yaw_rad(static_cast<float>(yaw_rad_));
  t.frames(frames_);
  t.raw_depth_bytes(raw_depth_bytes_);
  bus_.publishTelemetry(t);
}

}  // namespace murmur::robot_agent
