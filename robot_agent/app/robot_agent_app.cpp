#include "robot_agent/app/robot_agent_app.h"

#include <chrono>
#include <cmath>
#include <thread>

#include "common/util/dump_request.h"
#include "common/util/shutdown.h"
#include "common/util/steady_clock.h"
#include "robot_agent/app/full_data_node.h"
#include "robot_agent/app/gmm_backend.h"

namespace murmur::robot_agent {
namespace {
/// The configuration with the experiment's planning settings applied (E1-E4 differ in one key).
RobotAgentConfig withExperiment(RobotAgentConfig config) {
  config.planning = planningFor(config.planning, config.experiment.config);
  return config;
}

std::unique_ptr<MapBackend> makeBackend(const RobotAgentConfig& config, RobotBus& bus, std::uint16_t robot,
                                        std::uint16_t incarnation, const std::string& run_dir,
                                        std::shared_ptr<spdlog::logger> log) {
  if (config.experiment.fullData()) return std::make_unique<FullDataNode>(config, bus, robot, incarnation, run_dir, log);
  return std::make_unique<GmmBackend>(config, bus, robot, incarnation, run_dir, log);
}
}  // namespace

RobotAgentApp::RobotAgentApp(RobotAgentConfig config, std::uint16_t robot, std::uint16_t incarnation, std::string run_dir,
                             std::shared_ptr<spdlog::logger> log)
    : config_(withExperiment(std::move(config))),
      robot_(robot),
      incarnation_(incarnation),
      log_(std::move(log)),
      bus_(config_.dds, robot, incarnation, config_.network.ingest),
      map_(makeBackend(config_, bus_, robot, incarnation, run_dir, log_)),
      planning_(config_.planning, config_.mapping.grid, robot, incarnation, 0x9e3779b97f4a7c15ULL ^ robot),
      plan_report_(config_.planning.stall_after_s, config_.planning.give_up_after_s, log_),
      ingest_log_(config_.network.ingest_log_period_s, log_) {
  util::DumpRequest::install();
}

bool RobotAgentApp::listingIsMine(std::uint32_t tick) const {
  // A first incarnation has no predecessor that world_sim could still list; a restart is
  // listed for itself only at a tick world_sim started after it took the restart's hello,
  // i.e. after the tick that was current when the restart began.
  return incarnation_ <= 1 || tick > first_tick_seen_;
}

void RobotAgentApp::helloIfDue(bool now) {
  if (!now && util::steadySeconds() - last_hello_s_ < config_.robot.hello_period_s) return;
  bus_.sendHello();
  last_hello_s_ = util::steadySeconds();
}

void RobotAgentApp::drain(const TickEvent& last) {
  const double start = util::steadySeconds();
  double last_telemetry = -1e9;
  while (!util::Shutdown::requested() && util::steadySeconds() - start < config_.robot.drain_timeout_s) {
    exchange();
    map_->mark("change", last_tick_);
    const double now = util::steadySeconds();
    if (now - last_telemetry >= 0.25) {  // teammates compare digests from these
      publishTelemetry(last, msg::STATE_STOPPING);
      last_telemetry = now;
    }
    if (map_->drainDone()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

AgentOutcome RobotAgentApp::run() {
  bool joined = false;
  log_->info("robot {} incarnation {} waiting for world_sim", robot_, incarnation_);
  map_->mark("start", last_tick_);
  while (!util::Shutdown::requested()) {
    const std::optional<TickEvent> tick = bus_.nextTick(20);
    if (tick && first_tick_seen_ == 0) first_tick_seen_ = tick->tick;
    if (!tick) {
      if (!joined) helloIfDue();
      continue;
    }
    if (!tick->includes_me) {
      // Not (or no longer) waited for: announce ourselves until world_sim lists us.
      if (joined) log_->warn("world_sim no longer lists robot {} at tick {}; saying hello again", robot_, tick->tick);
      joined = false;
      helloIfDue();
      continue;
    }
    if (!joined && !listingIsMine(tick->tick)) {
      // Listed at the tick that was current when this incarnation started: world_sim may be
      // waiting for the previous incarnation (dead, not yet timed out). Acknowledge it without
      // a frame (world_sim ignores acks of another incarnation) and say hello until a later
      // tick lists us: only a hello world_sim took can make it list us again.
      const bool first = tick->tick == first_tick_seen_;
      if (first)
        log_->info("listed at tick {}, the tick current at start: maybe for incarnation {}; saying hello", tick->tick,
                   incarnation_ - 1);
      if (tick->camera_tick) bus_.sendFrameMissing(tick->tick);
      else bus_.sendAck(tick->tick);
      helloIfDue(first);
      continue;
    }
    if (!joined) log_->info("joined the team clock at tick {}", tick->tick);
    joined = true;
    const bool frame_ok = processTick(*tick);
    if (frame_ok) bus_.sendAck(tick->tick, state_ == msg::STATE_DONE);  // ACK_DONE lets world_sim end an explored run
    else bus_.sendFrameMissing(tick->tick);
    if (util::DumpRequest::take()) map_->dump("request");
    if (tick->final_tick) {
      // Quiescence: deliver what waits and let teammates catch up (bounded by the timeout).
      map_->mark("final_tick", last_tick_);
      if (config_.network.share_map || config_.experiment.fullData()) drain(*tick);
      map_->mark("drained", last_tick_);
      // Telemetry is best effort: three copies, so that the monitor (which waits for it) and
      // draining teammates hear the last report under loss.
      for (int copy = 0; copy < 3; ++copy) {
        if (copy > 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        publishTelemetry(*tick, msg::STATE_FINISHED);
      }
      bus_.flush(2000);
      map_->finish(2000);
      ingest_log_.update(bus_.ingestReport(), util::steadySeconds(), true);
      log_->info("final tick {} processed ({} ticks, {} frames, {} frames missing)", tick->tick, ticks_processed_, frames_,
                 frames_missing_);
      return AgentOutcome::kFinished;
    }
  }
  bus_.sendBye(last_tick_);
  bus_.flush(1000);
  map_->finish(0);
  ingest_log_.update(bus_.ingestReport(), util::steadySeconds(), true);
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
      if (config_.planning.enabled) plan(tick.tick, static_cast<double>(tick.stamp_ns) * 1e-9);
    } else {
      ++frames_missing_;
      frame_ok = false;
      log_->warn("no depth frame for camera tick {} within {:.1f} s", tick.tick, config_.robot.frame_wait_s);
    }
  }
  exchange();
  map_->mark("change", last_tick_);
  const double sim_s = static_cast<double>(tick.stamp_ns) * 1e-9;
  if (config_.robot.checkpoint_period_s > 0.0 && sim_s - last_checkpoint_s_ >= config_.robot.checkpoint_period_s) {
    map_->checkpoint();
    last_checkpoint_s_ = sim_s;
  }
  if (sim_s - last_telemetry_s_ >= config_.robot.telemetry_period_s)
    publishTelemetry(tick, state_ == msg::STATE_STARTING ? msg::STATE_EXPLORING : state_);
  return frame_ok;
}

void RobotAgentApp::processFrame(const SensorFrame& frame) {
  ++frames_;
  position_W_ = frame.T_W_B.translation();
  yaw_rad_ = std::atan2(frame.T_W_B.linear()(1, 0), frame.T_W_B.linear()(0, 0));
  const sensor::DepthImage image = frame.image();
  planning_.observe(image, position_W_, static_cast<double>(frame.stamp_ns) * 1e-9);
  map_->onFrame(image, position_W_, frame.stamp_ns, frame.tick);
}

void RobotAgentApp::plan(std::uint32_t tick, double now_s) {
  if (!planning_.dueAt(now_s)) return;
  const double start = util::steadySeconds();
  // E4 over the global grid: the team map's frontiers, for a search this replan starts.
  const ReplanOutcome outcome =
      planning_.replan(map_->localGrid(), position_W_, yaw_rad_, now_s, map_->frontiers(planning_));
  last_planning_ms_ = 1000.0 * (util::steadySeconds() - start);
  if (outcome.command && bus_.publishTrajectory(*outcome.command, tick) == 0)
    log_->error("could not send the trajectory of tick {}", tick);
  state_ = plan_report_.onOutcome(outcome, state_, position_W_, now_s, planning_.contacts());
  if (!outcome.view_delta.upsert.empty() || !outcome.view_delta.removed.empty()) {
    planning::ViewLibraryDelta delta = outcome.view_delta;
    delta.robot = robot_;
    delta.incarnation = incarnation_;
    if (config_.network.share_map) bus_.publishViewDelta(delta);
  }
}

void RobotAgentApp::exchange() {
  if (config_.network.share_map)
    for (const planning::ViewLibraryDelta& views : bus_.drainViewDeltas(view_rejects_)) planning_.mergeViews(views);
  planning_.addTeamPlaces(map_->exchange());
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
  t.local_entropy_bits(static_cast<float>(map_->localGrid().totalEntropyBits()));
  t.planning_ms(static_cast<float>(last_planning_ms_));
  t.views(static_cast<std::uint32_t>(planning_.views()));
  const dds::WriterStats view_stats = bus_.viewDeltaStats();
  t.view_delta_samples(view_stats.samples);
  t.view_delta_bytes(view_stats.payload_bytes);
  t.frames(frames_);
  t.collisions(static_cast<std::uint32_t>(planning_.contacts().contacts()));  // what its bumper noticed
  map_->fillTelemetry(t, view_rejects_);
  const IngestReport ingest = bus_.ingestReport();
  setIngestCounts(t, ingest);
  bus_.publishTelemetry(t);
  ingest_log_.update(ingest, util::steadySeconds(), false);
}

}  // namespace murmur::robot_agent
