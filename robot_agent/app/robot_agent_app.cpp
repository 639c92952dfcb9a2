#include "robot_agent/app/robot_agent_app.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/util/dump_request.h"
#include "common/util/shutdown.h"
#include "common/util/steady_clock.h"
#include "robot_agent/mapping/gmm/gmm_file.h"

namespace murmur::robot_agent {
namespace {
/// The configuration with the experiment's planning settings applied (E1-E4 differ in one key).
RobotAgentConfig withExperiment(RobotAgentConfig config) {
  config.planning = planningFor(config.planning, config.experiment.config);
  return config;
}
}  // namespace

std::uint64_t ingestDropped(const IngestReport& report) {
  return report.over_rate_samples + report.too_large_samples + report.untracked_dropped + report.queue_dropped;
}

void setIngestCounts(msg::Telemetry& telemetry, const IngestReport& report) {
  std::uint64_t samples = 0;
  std::uint64_t bytes = 0;
  for (const auto& [sender, counts] : report.by_sender) {
    samples += counts.accepted_samples;
    bytes += counts.accepted_bytes;
  }
  telemetry.ingest_accepted_samples(samples);
  telemetry.ingest_accepted_bytes(bytes);
  telemetry.ingest_over_rate_samples(report.over_rate_samples);
  telemetry.ingest_too_large_samples(report.too_large_samples);
  telemetry.ingest_untracked_dropped(report.untracked_dropped);
  telemetry.ingest_queue_dropped(report.queue_dropped);
}

RobotAgentApp::RobotAgentApp(RobotAgentConfig config, std::uint16_t robot, std::uint16_t incarnation, std::string run_dir,
                             std::shared_ptr<spdlog::logger> log)
    : config_(withExperiment(std::move(config))),
      robot_(robot),
      incarnation_(incarnation),
      run_dir_(std::move(run_dir)),
      log_(std::move(log)),
      bus_(config_.dds, robot, incarnation, config_.network.ingest),
      mapping_(config_.mapping, config_.network.merge, config_.network.outbox, config_.network.sync,
               static_cast<double>(config_.dds.team.bandwidth_bytes_per_s), robot, incarnation, config_.common.team.robots,
               util::steadySeconds),
      checkpoint_file_(stateDirOf(config_.robot, run_dir_), robot),
      planning_(config_.planning, config_.mapping.grid, robot, incarnation, 0x9e3779b97f4a7c15ULL ^ robot) {
  util::DumpRequest::install();
  if (config_.experiment.fullData()) {
    full_data_ = std::make_unique<FullDataNode>(config_, bus_.teamNode(), robot, incarnation, log_);
    return;  // no GMM map to recover
  }
  recover();
}

const mapping::OccupancyGrid& RobotAgentApp::localGrid() const {
  return full_data_ ? full_data_->localGrid() : mapping_.mapper().grid();
}

void RobotAgentApp::recover() {
  const CheckpointFile::Loaded loaded = checkpoint_file_.load();
  if (loaded.status == CheckpointFile::Loaded::Status::kNone) return;
  if (loaded.status == CheckpointFile::Loaded::Status::kUnusable) {
    log_->error("ignoring checkpoint: {}; starting with an empty map", loaded.message);
    return;
  }
  if (!mapping_.restore(loaded.checkpoint)) {
    log_->error("ignoring checkpoint {}: written by incarnation {}, this is incarnation {}", checkpoint_file_.path(),
                loaded.checkpoint.incarnation, incarnation_);
    return;
  }
  log_->info("recovered {} components ({} own) and {} contributions from {} (incarnation {})",
             loaded.checkpoint.components.size(), mapping_.ownComponents(), loaded.checkpoint.contributions.size(),
             checkpoint_file_.path(), loaded.checkpoint.incarnation);
}

void RobotAgentApp::saveCheckpoint() {
  if (!config_.network.share_map) return;
  if (const std::optional<std::string> error = checkpoint_file_.save(mapping_.checkpoint())) {
    log_->error("checkpoint not written: {}", *error);
    return;
  }
  ++checkpoints_;
}

bool RobotAgentApp::listingIsMine(std::uint32_t tick) const {
  // A first incarnation has no predecessor that world_sim could still list; a restart is
  // listed for itself only at a tick world_sim started after it took the restart's hello,
  // i.e. after the tick that was current when the restart began.
  return incarnation_ <= 1 || tick > first_tick_seen_;
}

bool RobotAgentApp::teamAgrees(double window_s) const {
  const auto [count, digest] = mapping_.digest();
  const double now = util::steadySeconds();
  for (const auto& [robot, peer] : peer_digests_)
    if (now - peer.heard_s <= window_s && (peer.count != count || peer.digest != digest)) return false;
  return true;
}

void RobotAgentApp::traceDigest(const char* event) {
  if (!config_.robot.digest_trace) return;
  if (!digest_trace_) {
    digest_trace_ = std::make_unique<sharing::DigestTrace>();
    const std::string path = stateDirOf(config_.robot, run_dir_) + "/robot_" + std::to_string(robot_) + ".digests.csv";
    if (const std::optional<std::string> error = sharing::DigestTrace::open(path, *digest_trace_))
      log_->error("no digest trace: {}", *error);
  }
  const auto [count, digest] = mapping_.digest();
  const double wall_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  digest_trace_->record(wall_s, last_tick_, incarnation_, event, count, mapping_.ownComponents(), digest);
}

void RobotAgentApp::logIngestDrops(bool force) {
  const double now = util::steadySeconds();
  if (!force && now - last_ingest_log_s_ < config_.network.ingest_log_period_s) return;
  const IngestReport report = bus_.ingestReport();
  const std::uint64_t dropped = ingestDropped(report);
  if (dropped == ingest_dropped_logged_) return;
  std::string senders;
  for (const auto& [sender, c] : report.by_sender) {
    if (c.over_rate_samples + c.too_large_samples == 0) continue;
    senders += fmt::format("{}robot {}: {} over rate ({} B), {} too large", senders.empty() ? "" : "; ", c.claimed_robot,
                           c.over_rate_samples, c.over_rate_bytes, c.too_large_samples);
  }
  log_->warn("ingest limits dropped {} TEAM samples since the last report ({} in all: {} over rate, {} too large, {} of "
             "untracked senders, {} from full queues){}{}",
             dropped - ingest_dropped_logged_, dropped, report.over_rate_samples, report.too_large_samples,
             report.untracked_dropped, report.queue_dropped, senders.empty() ? "" : "; by sender: ", senders);
  ingest_dropped_logged_ = dropped;
  last_ingest_log_s_ = now;
}

void RobotAgentApp::logSharingTotals() {
  const MappingTotals& m = mapping_.totals();
  const dds::WriterStats map = bus_.mapDeltaStats();
  const auto [count, digest] = mapping_.digest();
  log_->info("sharing: {} map deltas ({} B payload): {} components, {} supports fresh, {} components and {} supports "
             "re-sent ({} re-sends, {} returns); {} teammates' components merged, {} rejected; store {} components, digest "
             "{:016x}",
             map.samples, map.payload_bytes, m.components_sent, m.supports_sent, m.resent_components, m.resent_supports,
             m.resends, m.returns, m.remote_components, m.rejected, count, digest);
  const sharing::MapOutbox::SentBytes& o = mapping_.outbox().sent();
  log_->info("map bytes at the sender (estimated wire sizes): {} deltas, {} B headers, {} B components, {} B supports "
             "({} sent, {} updates held below the threshold), {} B re-sends",
             o.deltas, o.overhead_bytes, o.component_bytes, o.support_bytes, o.supports, o.supports_held, o.bulk_bytes);
  logIngestDrops(true);
}

void RobotAgentApp::drain(const TickEvent& last) {
  const double start = util::steadySeconds();
  double last_telemetry = -1e9;
  while (!util::Shutdown::requested() && util::steadySeconds() - start < config_.robot.drain_timeout_s) {
    exchangeMaps();
    if (full_data_) full_data_->exchange();
    traceDigest("change");
    const double now = util::steadySeconds();
    if (now - last_telemetry >= 0.25) {  // teammates compare digests from these
      publishTelemetry(last, msg::STATE_STOPPING);
      last_telemetry = now;
    }
    // Give teammates half a second of reports before trusting an agreement.
    const bool points_sent = !full_data_ || full_data_->allSent();
    if (mapping_.outbox().empty() && points_sent && now - start >= 0.5 && teamAgrees(0.6)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

AgentOutcome RobotAgentApp::run() {
  bool joined = false;
  double last_hello = -1e9;
  log_->info("robot {} incarnation {} waiting for world_sim", robot_, incarnation_);
  traceDigest("start");
  while (!util::Shutdown::requested()) {
    const std::optional<TickEvent> tick = bus_.nextTick(20);
    if (tick && first_tick_seen_ == 0) first_tick_seen_ = tick->tick;
    if (!tick) {
      if (!joined && util::steadySeconds() - last_hello >= config_.robot.hello_period_s) {
        bus_.sendHello();
        last_hello = util::steadySeconds();
      }
      continue;
    }
    if (!tick->includes_me) {
      // Not (or no longer) waited for: announce ourselves until world_sim lists us.
      if (joined) log_->warn("world_sim no longer lists robot {} at tick {}; saying hello again", robot_, tick->tick);
      joined = false;
      if (util::steadySeconds() - last_hello >= config_.robot.hello_period_s) {
        bus_.sendHello();
        last_hello = util::steadySeconds();
      }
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
      if (first || util::steadySeconds() - last_hello >= config_.robot.hello_period_s) {
        bus_.sendHello();
        last_hello = util::steadySeconds();
      }
      continue;
    }
    if (!joined) log_->info("joined the team clock at tick {}", tick->tick);
    joined = true;
    const bool frame_ok = processTick(*tick);
    if (frame_ok) bus_.sendAck(tick->tick, state_ == msg::STATE_DONE);  // ACK_DONE lets world_sim end an explored run
    else bus_.sendFrameMissing(tick->tick);
    if (util::DumpRequest::take()) dumpMap("request");
    if (tick->final_tick) {
      // Quiescence: deliver what waits and let teammates catch up (bounded by the timeout).
      traceDigest("final_tick");
      if (config_.network.share_map || full_data_) drain(*tick);
      traceDigest("drained");
      publishTelemetry(*tick, msg::STATE_STOPPING);
      bus_.flush(2000);
      if (full_data_) {
        full_data_->flush(2000);
        full_data_->report(run_dir_);
      }
      saveCheckpoint();
      dumpMap("final");
      log_->info("final tick {} processed ({} ticks, {} frames, {} frames missing)", tick->tick, ticks_processed_, frames_,
                 frames_missing_);
      logSharingTotals();
      return AgentOutcome::kFinished;
    }
  }
  bus_.sendBye(last_tick_);
  bus_.flush(1000);
  if (full_data_) full_data_->report(run_dir_);
  saveCheckpoint();
  dumpMap("final");
  log_->info("stopping on request after tick {}", last_tick_);
  logSharingTotals();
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
  exchangeMaps();
  if (full_data_) {
    const std::vector<PlanningNode::TeamPlace> places = full_data_->exchange();
    planning_.addTeamPlaces(places);
  }
  traceDigest("change");
  const double sim_s = static_cast<double>(tick.stamp_ns) * 1e-9;
  if (config_.robot.checkpoint_period_s > 0.0 && sim_s - last_checkpoint_s_ >= config_.robot.checkpoint_period_s) {
    saveCheckpoint();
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
  if (full_data_) {
    full_data_->onFrame(image, position_W_, frame.stamp_ns, frame.tick);
    return;
  }
  const mapping::FrameStats stats = mapping_.onFrame(image, position_W_, frame.stamp_ns);
  log_->debug("frame {}: {} points, {} novel, {} matched, {} new components, {:.1f} ms", frame.tick, stats.points_in,
              stats.novel, stats.matched, stats.new_components, 1000.0 * stats.timings.total_s);
}

void RobotAgentApp::plan(std::uint32_t tick, double now_s) {
  if (!planning_.dueAt(now_s)) return;
  const double start = util::steadySeconds();
  // E4 over the global grid: the team map's frontiers, for a search this replan starts.
  std::vector<Eigen::Vector3d> frontiers_W = full_data_ ? full_data_->frontiers(planning_) : std::vector<Eigen::Vector3d>{};
  const ReplanOutcome outcome = planning_.replan(localGrid(), position_W_, yaw_rad_, now_s, std::move(frontiers_W));
  last_planning_ms_ = 1000.0 * (util::steadySeconds() - start);
  if (outcome.left && !stall_reported_) {
    log_->warn("its plans kept it within {:.2f} m of ({:.2f}, {:.2f}, {:.2f}) for {:.0f} s while exploring (last plan: {}); "
               "its plans must leave there now: {}",
               outcome.left->radius_m, outcome.left->centre_W.x(), outcome.left->centre_W.y(), outcome.left->centre_W.z(),
               config_.planning.stall_after_s, last_command_.empty() ? "none" : last_command_,
               planning::toString(outcome.status));
    stall_reported_ = true;
  } else if (!outcome.left && !outcome.pending) {
    stall_reported_ = false;
  }
  if (outcome.command) {
    last_command_ = fmt::format("reward {:.3f} (information {:.3f} nats, distance gain {:.3f} m), actions {}",
                                outcome.reward, outcome.information_nats, outcome.distance_gain_m,
                                fmt::join(outcome.actions, " "));
    if (outcome.brake)
      log_->info("braking at t = {:.1f} s at ({:.2f}, {:.2f}, {:.2f}): no new plan ({}), so it stops where its own "
                 "camera confirmed the way",
                 now_s, position_W_.x(), position_W_.y(), position_W_.z(), planning::toString(outcome.status));
    log_->debug("{} at t = {:.1f} s from ({:.2f}, {:.2f}, {:.2f}): {}, {} iterations",
                outcome.retreat ? "retreat" : (outcome.brake ? "brake" : (outcome.escape ? "escape plan" : "plan")),
                now_s, position_W_.x(), position_W_.y(), position_W_.z(), last_command_, outcome.iterations);
    if (bus_.publishTrajectory(*outcome.command, tick) == 0) log_->error("could not send the trajectory of tick {}", tick);
    state_ = msg::STATE_EXPLORING;
  } else if (outcome.status == planning::PlannerStatus::kNothingToGain) {
    if (state_ != msg::STATE_DONE) log_->info("nothing left worth exploring within reach at t = {:.1f} s", now_s);
    state_ = msg::STATE_DONE;
  } else if (outcome.pinned) {
    ++plans_failed_;
    if (state_ != msg::STATE_DONE)
      log_->warn("stopped {} times at ({:.2f}, {:.2f}, {:.2f}) by something its map does not hold; cannot get free: "
                 "reporting done",
                 planning_.contacts().hitsAt(position_W_), position_W_.x(), position_W_.y(), position_W_.z());
    state_ = msg::STATE_DONE;
  } else if (outcome.stuck) {
    ++plans_failed_;
    if (state_ != msg::STATE_DONE)
      log_->warn("no safe plan for {:.0f} s at ({:.2f}, {:.2f}, {:.2f}), last: {}; cannot move on: reporting done",
                 config_.planning.give_up_after_s, position_W_.x(), position_W_.y(), position_W_.z(),
                 planning::toString(outcome.status));
    state_ = msg::STATE_DONE;
  } else if (!outcome.pending) {  // pending: the search started ahead runs on the worker
    ++plans_failed_;
    log_->debug("replan at t = {:.1f} s: {}; keeping the last safe plan", now_s, planning::toString(outcome.status));
  }
  if (!outcome.view_delta.upsert.empty() || !outcome.view_delta.removed.empty()) {
    planning::ViewLibraryDelta delta = outcome.view_delta;
    delta.robot = robot_;
    delta.incarnation = incarnation_;
    if (config_.network.share_map) bus_.publishViewDelta(delta);
  }
}

void RobotAgentApp::exchangeMaps() {
  if (!config_.network.share_map) return;
  for (const planning::ViewLibraryDelta& views : bus_.drainViewDeltas(view_rejects_)) planning_.mergeViews(views);
  const double now = util::steadySeconds();
  for (const sharing::PeerReport& report : bus_.drainPeerReports()) {
    if (report.robot == 0 || report.robot > config_.common.team.robots) continue;
    peer_digests_[report.robot] = {report.store_count, report.store_digest, now};
    mapping_.onPeerReport(report, now);
  }
  for (const DecodedDelta& decoded : bus_.drainMapDeltas()) {
    const sharing::MergeResult merged = mapping_.onRemote(decoded.delta, decoded.undecodable, now);
    // Where teammates' sensors were: places their bodies have been, for the planner's roadmap.
    std::vector<PlanningNode::TeamPlace> places;
    for (const mapping::GaussianComponent& c : merged.new_components)
      places.push_back({static_cast<std::uint32_t>(c.id.value >> 32), c.id.counter(), c.origin_W.cast<double>()});
    planning_.addTeamPlaces(places);
    const std::string problem = !decoded.first_problem.empty() ? decoded.first_problem : merged.first_reason;
    // Rejects are counted in telemetry; the log says so at most once a minute.
    if (!problem.empty() && util::steadySeconds() - last_reject_log_s_ > 60.0) {
      log_->warn("rejected data from robot {} ({} total so far): {}", decoded.delta.sender, mapping_.totals().rejected, problem);
      last_reject_log_s_ = util::steadySeconds();
    }
  }
  mapping_.syncTeam(now);
  while (std::optional<sharing::TeamDelta> delta = mapping_.nextOutgoing(util::steadySeconds())) {
    if (!bus_.publishMapDelta(*delta)) log_->error("could not publish map delta {} ({} components)", delta->seq, delta->added.size());
  }
}

void RobotAgentApp::dumpMap(const std::string& tag) {
  if (run_dir_.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(run_dir_ + "/maps", ec);
  const std::string base = run_dir_ + "/maps/robot_" + std::to_string(robot_) + (tag == "final" ? "" : "_" + tag);
  const mapping::GmmFile::Result bin = mapping::GmmFile::save(base + ".gmm", mapping_.mapper().store());
  const mapping::GmmFile::Result ply = mapping::GmmFile::writePly(base + ".ply", mapping_.mapper().store());
  if (bin.ok && ply.ok) log_->info("map written: {}.gmm and .ply ({} components)", base, bin.components);
  else log_->error("map dump failed: {} {}", bin.message, ply.message);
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
  const MappingTotals& m = mapping_.totals();
  const auto [count, digest] = mapping_.digest();
  t.components(static_cast<std::uint32_t>(count));
  t.own_components(static_cast<std::uint32_t>(mapping_.ownComponents()));
  t.map_bytes(static_cast<std::uint32_t>(mapping_.mapper().store().memoryBytes()));
  t.map_digest(digest);
  t.local_entropy_bits(static_cast<float>(localGrid().totalEntropyBits()));
  t.mapping_ms(static_cast<float>(m.last_mapping_ms));
  t.planning_ms(static_cast<float>(last_planning_ms_));
  t.points_ms(static_cast<float>(1000.0 * m.last_timings.points_s));
  t.slide_ms(static_cast<float>(1000.0 * m.last_timings.slide_s));
  t.novelty_ms(static_cast<float>(1000.0 * m.last_timings.novelty_s));
  t.integrate_ms(static_cast<float>(1000.0 * m.last_timings.integrate_s));
  t.update_ms(static_cast<float>(1000.0 * m.last_timings.update_s));
  t.em_ms(static_cast<float>(1000.0 * m.last_timings.em_s));
  t.views(static_cast<std::uint32_t>(planning_.views()));
  const dds::WriterStats view_stats = bus_.viewDeltaStats();
  t.view_delta_samples(view_stats.samples);
  t.view_delta_bytes(view_stats.payload_bytes);
  t.frames(frames_);
  t.points_in(m.points_in);
  t.points_novel(m.points_novel);
  t.points_matched(m.points_matched);
  t.components_created(m.components_created);
  const dds::WriterStats map_stats = bus_.mapDeltaStats();
  t.map_delta_samples(map_stats.samples);
  t.map_delta_bytes(map_stats.payload_bytes);
  t.novel_points_bytes(m.novel_points_bytes);
  t.raw_depth_bytes(m.raw_depth_bytes);
  t.rejected_messages(static_cast<std::uint32_t>(m.rejected + view_rejects_));
  t.collisions(static_cast<std::uint32_t>(planning_.contacts().contacts()));  // what its bumper noticed
  if (full_data_) full_data_->fillTelemetry(t, m.rejected + view_rejects_);  // E2/E4: the point pipeline's counters
  for (const auto& [sender, counts] : mapping_.rejectsBySender()) {
    for (std::size_t reason = 0; reason < counts.size(); ++reason) {
      if (counts[reason] == 0 || t.rejects().size() == 256) continue;
      msg::RejectCount r;
      r.sender(sender);
      r.reason(static_cast<std::uint8_t>(reason));
      r.count(counts[reason]);
      t.rejects().push_back(r);
    }
  }
  if (m.undecodable > 0 && t.rejects().size() < 256) {
    msg::RejectCount r;  // the codec does not know a sender's intent: reason 6, sender 0
    r.reason(static_cast<std::uint8_t>(sharing::RejectReason::kCount));
    r.count(static_cast<std::uint32_t>(m.undecodable));
    t.rejects().push_back(r);
  }
  RobotBus::setTeamView(t, mapping_.ownerViews());
  t.recovered_components(static_cast<std::uint32_t>(m.recovered_components));
  t.returned_components(static_cast<std::uint32_t>(m.returned_components));
  t.resends(static_cast<std::uint32_t>(m.resends));
  t.returns(static_cast<std::uint32_t>(m.returns));
  t.checkpoints(checkpoints_);
  t.pending_bytes(static_cast<std::uint32_t>(mapping_.outbox().pendingBytes()));
  t.components_sent(m.components_sent);
  t.supports_sent(m.supports_sent);
  t.resent_components(m.resent_components);
  t.resent_supports(m.resent_supports);
  setIngestCounts(t, bus_.ingestReport());
  bus_.publishTelemetry(t);
  logIngestDrops(false);
}

}  // namespace murmur::robot_agent
