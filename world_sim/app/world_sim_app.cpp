#include "world_sim/app/world_sim_app.h"

#include <chrono>
#include <thread>

#include "common/util/shutdown.h"

namespace murmur::world_sim {
namespace {

const char* eventName(RobotEventKind kind) {
  switch (kind) {
    case RobotEventKind::kJoined: return "joined";
    case RobotEventKind::kRestarted: return "restarted";
    case RobotEventKind::kLeft: return "left";
    case RobotEventKind::kDeclaredDead: return "declared_dead";
  }
  return "unknown";
}

const char* stateName(RobotRecord::State state) {
  switch (state) {
    case RobotRecord::State::kPending: return "pending";
    case RobotRecord::State::kLive: return "live";
    case RobotRecord::State::kDead: return "dead";
    case RobotRecord::State::kLeft: return "left";
  }
  return "unknown";
}

}  // namespace

WorldSimApp::WorldSimApp(WorldSimConfig config, std::shared_ptr<spdlog::logger> log)
    : config_(std::move(config)),
      log_(std::move(log)),
      bus_(config_.dds),
      coordinator_(LockstepCoordinator::Config{config_.common.clock.ack_timeout_s}) {
  wall_start_s_ = wallNow();
}

double WorldSimApp::wallNow() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void WorldSimApp::handleAck(const AckEvent& event, double now_s) {
  switch (event.kind) {
    case AckEvent::Kind::kHello: coordinator_.onHello(event.robot, event.incarnation); break;
    case AckEvent::Kind::kBye: coordinator_.onBye(event.robot, event.incarnation); break;
    case AckEvent::Kind::kAck:
    case AckEvent::Kind::kFrameMissing: coordinator_.onAck(event.robot, event.incarnation, event.tick, now_s); break;
  }
}

void WorldSimApp::logEvents() {
  for (const RobotEvent& e : coordinator_.takeEvents()) {
    const char* name = eventName(e.kind);
    if (e.kind == RobotEventKind::kDeclaredDead)
      log_->warn("robot {} (incarnation {}) declared dead at tick {}: no ack for {:.1f} s", e.robot, e.incarnation, e.tick,
                 config_.common.clock.ack_timeout_s);
    else
      log_->info("robot {} (incarnation {}) {} at tick {}", e.robot, e.incarnation, name, e.tick);
    events_.push_back({{"event", name}, {"robot", e.robot}, {"incarnation", e.incarnation}, {"tick", e.tick}});
  }
}

bool WorldSimApp::waitForTeam() {
  const int expected = config_.common.team.robots;
  const double deadline = wallNow() + config_.common.clock.startup_timeout_s;
  log_->info("waiting up to {:.0f} s for {} robots to say hello", config_.common.clock.startup_timeout_s, expected);
  while (!util::Shutdown::requested() && wallNow() < deadline &&
         coordinator_.presentCount() < static_cast<std::size_t>(expected)) {
    if (auto ack = bus_.nextAck(50)) handleAck(*ack, wallNow());
  }
  if (util::Shutdown::requested()) return false;
  if (coordinator_.presentCount() < static_cast<std::size_t>(expected))
    log_->warn("only {} of {} robots said hello within {:.0f} s; starting without the others", coordinator_.presentCount(),
               expected, config_.common.clock.startup_timeout_s);
  return coordinator_.presentCount() > 0;
}

void WorldSimApp::runTick(std::uint32_t tick, std::uint32_t total) {
  const config::ClockConfig& clock = config_.common.clock;
  const double tick_wall_start = wallNow();
  coordinator_.beginTick(tick, tick_wall_start);
  logEvents();
  const auto stamp_ns = static_cast<std::uint64_t>(tick * clock.tick_period_s * 1e9 + 0.5);
  const bool camera = (tick % static_cast<std::uint32_t>(clock.camera_every_ticks)) == 0;
  if (!bus_.publishClock(tick, stamp_ns, camera, tick == total, coordinator_.liveRobots())) ++clock_failures_;

  const bool lockstep = clock.mode == config::ClockMode::kLockstep;
  const double min_wall = lockstep ? (clock.max_real_time_factor > 0.0 ? clock.tick_period_s / clock.max_real_time_factor : 0.0)
                                   : clock.tick_period_s / clock.real_time_factor;
  // Lockstep: wait for every live robot (or its timeout). Free-running: only the pace.
  while (!util::Shutdown::requested()) {
    const double now = wallNow();
    const bool acked = coordinator_.tickComplete(now);
    logEvents();
    const bool paced = now - tick_wall_start >= min_wall;
    if (paced && (acked || !lockstep)) break;
    const double wait_s = acked ? min_wall - (now - tick_wall_start) : 0.005;
    if (auto ack = bus_.nextAck(std::max(1, static_cast<int>(wait_s * 1000.0)))) handleAck(*ack, wallNow());
  }
  // Drain what arrived meanwhile so that hellos are seen before the next tick starts.
  while (auto ack = bus_.nextAck(0)) handleAck(*ack, wallNow());
}

RunOutcome WorldSimApp::run() {
  if (!waitForTeam()) {
    outcome_ = util::Shutdown::requested() ? RunOutcome::kInterrupted : RunOutcome::kNoRobots;
    if (outcome_ == RunOutcome::kNoRobots) log_->error("no robot said hello within {:.0f} s", config_.common.clock.startup_timeout_s);
    return outcome_;
  }
  const std::uint32_t total = config_.common.ticks();
  const double run_start = wallNow();
  double last_progress = run_start;
  log_->info("starting {} ticks of {:.3f} s ({} mode)", total, config_.common.clock.tick_period_s,
             config_.common.clock.mode == config::ClockMode::kLockstep ? "lockstep" : "free-running");
  for (std::uint32_t tick = 1; tick <= total; ++tick) {
    if (util::Shutdown::requested()) {
      outcome_ = RunOutcome::kInterrupted;
      break;
    }
    runTick(tick, total);
    ticks_done_ = tick;
    const double now = wallNow();
    if (now - last_progress >= 2.0 || tick == total) {
      const double sim_s = tick * config_.common.clock.tick_period_s;
      log_->info("tick {}/{} sim {:.1f} s, {} live robots, real-time factor {:.2f}", tick, total, sim_s,
                 coordinator_.liveRobots().size(), sim_s / std::max(1e-9, now - run_start));
      last_progress = now;
    }
  }
  wall_run_s_ = wallNow() - run_start;
  return outcome_;
}

nlohmann::json WorldSimApp::summary() const {
  const double sim_s = ticks_done_ * config_.common.clock.tick_period_s;
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& [id, r] : coordinator_.records()) {
    robots.push_back({{"robot", id},
                      {"state", stateName(r.state)},
                      {"incarnation", r.incarnation},
                      {"joined_tick", r.joined_tick},
                      {"acked_ticks", r.acked_ticks},
                      {"last_acked_tick", r.last_acked_tick},
                      {"out_of_order_acks", r.out_of_order},
                      {"restarts", r.restarts},
                      {"dead_at_tick", r.dead_at_tick ? nlohmann::json(*r.dead_at_tick) : nlohmann::json(nullptr)}});
  }
  const char* outcome = outcome_ == RunOutcome::kCompleted ? "completed" : outcome_ == RunOutcome::kInterrupted ? "interrupted" : "no_robots";
  return {{"outcome", outcome},
          {"ticks_planned", config_.common.ticks()},
          {"ticks_done", ticks_done_},
          {"tick_period_s", config_.common.clock.tick_period_s},
          {"simulated_s", sim_s},
          {"wall_s", wall_run_s_},
          {"real_time_factor", wall_run_s_ > 0 ? sim_s / wall_run_s_ : 0.0},
          {"clock_publish_failures", clock_failures_},
          {"robots", robots},
          {"events", events_}};
}

}  // namespace murmur::world_sim
