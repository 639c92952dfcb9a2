#include "world_sim/app/world_sim_app.h"

#include <sys/resource.h>

#include <chrono>
#include <thread>

#include "common/util/shutdown.h"
#include "common/util/steady_clock.h"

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

/// CPU seconds this process used so far (user + system, all threads).
double processCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

nlohmann::json collisionJson(const CollisionEvent& c) {
  const Eigen::Vector3d& p = c.contact.position_W;
  return {{"event", "collision"}, {"robot", c.robot}, {"time_s", c.contact.start_s}, {"position", {p.x(), p.y(), p.z()}},
          {"nearest_triangle_m", c.contact.nearest_triangle_m}, {"ticks", c.contact.ticks}, {"open", c.contact.open}};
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
      world_(scene::loadWorld(config_.world)),
      camera_(render::CameraModel::fromConfig(config_.sensor.camera)),
      bus_(config_.dds, config_.common.team.robots),
      coordinator_(LockstepCoordinator::Config{config_.common.clock.ack_timeout_s}) {
  const Eigen::Vector3d size = world_.bounds_W.sizes();
  log_->info("world: {} triangles, {} models, {:.1f} x {:.1f} x {:.1f} m", world_.mesh.triangleCount(), world_.models.size(),
             size.x(), size.y(), size.z());
  renderer_ = std::make_unique<render::DepthRenderer>(world_.mesh, config_.sensor.render);
  checker_ = std::make_unique<motion::CollisionChecker>(world_.mesh, config_.sim.collision);
  fleet_ = std::make_unique<RobotFleet>(*checker_, config_.sim, world_, config_.common.team.robots);
  for (int r = 1; r <= config_.common.team.robots; ++r) {
    const Eigen::Vector3d p = fleet_->body(static_cast<std::uint16_t>(r)).state().position_W;
    log_->info("robot {} starts at ({:.2f}, {:.2f}, {:.2f})", r, p.x(), p.y(), p.z());
  }
  depth_buffer_.resize(camera_.pixelCount());
}

void WorldSimApp::handleAck(const AckEvent& event, double now_s) {
  if (event.kind == AckEvent::Kind::kAck || event.kind == AckEvent::Kind::kFrameMissing) {
    std::uint32_t& seq = announced_cmd_seq_[event.robot];
    seq = std::max(seq, event.cmd_seq);
  }
  if (event.kind == AckEvent::Kind::kHello) announced_cmd_seq_[event.robot] = 0;  // a new incarnation numbers anew
  switch (event.kind) {
    case AckEvent::Kind::kHello: coordinator_.onHello(event.robot, event.incarnation); break;
    case AckEvent::Kind::kBye: coordinator_.onBye(event.robot, event.incarnation); break;
    case AckEvent::Kind::kAck:
      done_[event.robot] = event.done;
      coordinator_.onAck(event.robot, event.incarnation, event.tick, now_s);
      break;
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
  const double deadline = util::steadySeconds() + config_.common.clock.startup_timeout_s;
  log_->info("waiting up to {:.0f} s for {} robots to say hello", config_.common.clock.startup_timeout_s, expected);
  while (!util::Shutdown::requested() && util::steadySeconds() < deadline &&
         coordinator_.presentCount() < static_cast<std::size_t>(expected)) {
    if (auto ack = bus_.nextAck(50)) handleAck(*ack, util::steadySeconds());
  }
  if (util::Shutdown::requested()) return false;
  if (coordinator_.presentCount() < static_cast<std::size_t>(expected))
    log_->warn("only {} of {} robots said hello within {:.0f} s; starting without the others", coordinator_.presentCount(),
               expected, config_.common.clock.startup_timeout_s);
  return coordinator_.presentCount() > 0;
}

void WorldSimApp::runTick(std::uint32_t tick, std::uint32_t total) {
  const config::ClockConfig& clock = config_.common.clock;
  const double tick_wall_start = util::steadySeconds();
  coordinator_.beginTick(tick, tick_wall_start);
  logEvents();
  const auto stamp_ns = static_cast<std::uint64_t>(tick * clock.tick_period_s * 1e9 + 0.5);
  const bool camera = (tick % static_cast<std::uint32_t>(config_.ticksPerFrame())) == 0;
  const std::vector<std::uint16_t> live = coordinator_.liveRobots();
  moveRobots(static_cast<double>(stamp_ns) * 1e-9, live);
  if (camera) renderFrames(tick, stamp_ns, live);
  if (!bus_.publishClock(tick, stamp_ns, camera, tick == total, coordinator_.liveRobots())) ++clock_failures_;

  const bool lockstep = clock.mode == config::ClockMode::kLockstep;
  const double min_wall = lockstep ? (clock.max_real_time_factor > 0.0 ? clock.tick_period_s / clock.max_real_time_factor : 0.0)
                                   : clock.tick_period_s / clock.real_time_factor;
  // Lockstep: wait for every live robot (or its timeout). Free-running: only the pace.
  while (!util::Shutdown::requested()) {
    const double now = util::steadySeconds();
    const bool acked = coordinator_.tickComplete(now);
    logEvents();
    const bool paced = now - tick_wall_start >= min_wall;
    if (paced && (acked || !lockstep)) break;
    const double wait_s = acked ? min_wall - (now - tick_wall_start) : 0.005;
    if (auto ack = bus_.nextAck(std::max(1, static_cast<int>(wait_s * 1000.0)))) handleAck(*ack, util::steadySeconds());
  }
  // Drain what arrived meanwhile so that hellos are seen before the next tick starts.
  while (auto ack = bus_.nextAck(0)) handleAck(*ack, util::steadySeconds());
  if (lockstep) awaitAnnouncedCommands();
}

void WorldSimApp::moveRobots(double t_s, const std::vector<std::uint16_t>& live) {
  for (CommandEvent& cmd : bus_.drainCommands()) fleet_->command(cmd.robot, cmd.seq, std::move(cmd.trajectory));
  if (bus_.rejectedCommands() > 0 && bus_.lastRejection() != last_rejection_logged_) {
    log_->warn("rejected a trajectory command ({} so far): {}", bus_.rejectedCommands(), bus_.lastRejection());
    last_rejection_logged_ = bus_.lastRejection();
  }
  for (const CollisionEvent& c : fleet_->step(live, t_s)) {
    const Eigen::Vector3d& p = c.contact.position_W;
    log_->warn("robot {} touched the world at t = {:.2f} s at ({:.2f}, {:.2f}, {:.2f}), {:.3f} m from the nearest triangle", c.robot,
               c.contact.start_s, p.x(), p.y(), p.z(), c.contact.nearest_triangle_m);
  }
}

void WorldSimApp::renderFrames(std::uint32_t tick, std::uint64_t stamp_ns, const std::vector<std::uint16_t>& live) {
  for (std::uint16_t robot : live) {
    const Eigen::Isometry3d T_W_B = fleet_->body(robot).T_W_B();
    const Eigen::Isometry3d T_W_C = T_W_B * camera_.T_B_C;
    const double start = util::steadySeconds();
    const std::uint64_t seed = config_.sensor.noise_seed ^ (std::uint64_t{robot} << 40) ^ tick;
    renderer_->render(camera_, T_W_C, depth_buffer_, seed);
    render_wall_s_ += util::steadySeconds() - start;
    const FrameOut frame{robot, tick, stamp_ns, T_W_B, {camera_, depth_buffer_, T_W_C}};
    if (bus_.publishFrame(frame)) ++frames_published_;
  }
}

void WorldSimApp::awaitAnnouncedCommands() {
  // An ack names the last command its robot sent; commands travel on their own topic and
  // may trail the ack, so wait (bounded) until they are in before the next tick moves robots.
  const double deadline = util::steadySeconds() + config_.sim.command_wait_s;
  for (;;) {
    bool missing = false;
    for (const auto& [robot, seq] : announced_cmd_seq_)
      if (seq > fleet_->lastCommandSeq(robot) && fleet_->contains(robot)) missing = true;
    if (!missing || util::steadySeconds() > deadline || util::Shutdown::requested()) return;
    for (CommandEvent& cmd : bus_.drainCommands()) fleet_->command(cmd.robot, cmd.seq, std::move(cmd.trajectory));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

RunOutcome WorldSimApp::run() {
  if (!waitForTeam()) {
    outcome_ = util::Shutdown::requested() ? RunOutcome::kInterrupted : RunOutcome::kNoRobots;
    if (outcome_ == RunOutcome::kNoRobots) log_->error("no robot said hello within {:.0f} s", config_.common.clock.startup_timeout_s);
    return outcome_;
  }
  std::uint32_t total = config_.common.ticks();
  const double run_start = util::steadySeconds();
  const double cpu_start = processCpuSeconds();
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
    if (tick < total && explorationFinished(tick * config_.common.clock.tick_period_s)) {
      log_->info("every robot reports nothing left to explore at sim {:.1f} s: ending the run", tick * config_.common.clock.tick_period_s);
      outcome_ = RunOutcome::kExplored;
      total = tick + 1;  // one more tick, published as final, so everyone ends cleanly
    }
    const double now = util::steadySeconds();
    if (now - last_progress >= 2.0 || tick == total) {
      const double sim_s = tick * config_.common.clock.tick_period_s;
      log_->info("tick {}/{} sim {:.1f} s, {} live robots, real-time factor {:.2f}", tick, total, sim_s,
                 coordinator_.liveRobots().size(), sim_s / std::max(1e-9, now - run_start));
      last_progress = now;
    }
  }
  wall_run_s_ = util::steadySeconds() - run_start;
  cpu_run_s_ = processCpuSeconds() - cpu_start;
  return outcome_;
}

bool WorldSimApp::explorationFinished(double sim_s) {
  if (config_.sim.end_when_explored_s <= 0.0) return false;
  const std::vector<std::uint16_t> live = coordinator_.liveRobots();
  bool all = !live.empty();
  for (const std::uint16_t robot : live) all = all && done_.count(robot) > 0 && done_.at(robot);
  if (!all) {
    all_done_since_s_ = -1.0;
    return false;
  }
  if (all_done_since_s_ < 0.0) all_done_since_s_ = sim_s;
  return sim_s - all_done_since_s_ >= config_.sim.end_when_explored_s;
}

nlohmann::json WorldSimApp::summary() const {
  const double sim_s = ticks_done_ * config_.common.clock.tick_period_s;
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& [id, r] : coordinator_.records()) {
    const Eigen::Vector3d p = fleet_->contains(id) ? fleet_->body(id).state().position_W : Eigen::Vector3d::Zero();
    robots.push_back({{"robot", id},
                      {"collisions", fleet_->contains(id) ? fleet_->collisions(id) : 0},
                      {"final_position", {p.x(), p.y(), p.z()}},
                      {"state", stateName(r.state)},
                      {"incarnation", r.incarnation},
                      {"joined_tick", r.joined_tick},
                      {"acked_ticks", r.acked_ticks},
                      {"last_acked_tick", r.last_acked_tick},
                      {"out_of_order_acks", r.out_of_order},
                      {"restarts", r.restarts},
                      {"dead_at_tick", r.dead_at_tick ? nlohmann::json(*r.dead_at_tick) : nlohmann::json(nullptr)}});
  }
  // The robots' lifecycle events and their contacts (one event each), in time order.
  nlohmann::json events = nlohmann::json::array();
  const std::vector<CollisionEvent> collisions = fleet_->collisionEvents();
  std::size_t next = 0;
  for (const nlohmann::json& e : events_) {
    const double tick_s = e["tick"].get<double>() * config_.common.clock.tick_period_s;
    while (next < collisions.size() && collisions[next].contact.start_s < tick_s) events.push_back(collisionJson(collisions[next++]));
    events.push_back(e);
  }
  while (next < collisions.size()) events.push_back(collisionJson(collisions[next++]));
  const char* outcome = outcome_ == RunOutcome::kCompleted   ? "completed"
                        : outcome_ == RunOutcome::kExplored  ? "explored"
                        : outcome_ == RunOutcome::kInterrupted ? "interrupted"
                                                               : "no_robots";
  return {{"outcome", outcome},
          {"ticks_planned", config_.common.ticks()},
          {"ticks_done", ticks_done_},
          {"tick_period_s", config_.common.clock.tick_period_s},
          {"simulated_s", sim_s},
          {"wall_s", wall_run_s_},
          {"real_time_factor", wall_run_s_ > 0 ? sim_s / wall_run_s_ : 0.0},
          {"cpu_s", cpu_run_s_},
          {"cpu_ms_per_tick", ticks_done_ ? 1000.0 * cpu_run_s_ / ticks_done_ : 0.0},
          {"cpu_share_at_real_time", sim_s > 0 ? cpu_run_s_ / sim_s : 0.0},
          {"clock_publish_failures", clock_failures_},
          {"collisions", fleet_->totalCollisions()},
          {"frames_published", frames_published_},
          {"render_ms_per_frame", frames_published_ ? 1000.0 * render_wall_s_ / frames_published_ : 0.0},
          {"rejected_commands", bus_.rejectedCommands()},
          {"world", {{"triangles", world_.mesh.triangleCount()}, {"models", world_.models.size()},
                     {"bounds_min", {world_.bounds_W.min().x(), world_.bounds_W.min().y(), world_.bounds_W.min().z()}},
                     {"bounds_max", {world_.bounds_W.max().x(), world_.bounds_W.max().y(), world_.bounds_W.max().z()}}}},
          {"robots", robots},
          {"events", events}};
}

}  // namespace murmur::world_sim
