#include "robot_agent/app/gmm_backend.h"

#include <chrono>
#include <filesystem>

#include "common/util/steady_clock.h"
#include "robot_agent/mapping/gmm/gmm_file.h"

namespace murmur::robot_agent {

GmmBackend::GmmBackend(const RobotAgentConfig& config, RobotBus& bus, std::uint16_t robot, std::uint16_t incarnation,
                       std::string run_dir, std::shared_ptr<spdlog::logger> log)
    : share_map_(config.network.share_map),
      team_robots_(config.common.team.robots),
      digest_trace_on_(config.robot.digest_trace),
      state_dir_(stateDirOf(config.robot, run_dir)),
      run_dir_(std::move(run_dir)),
      robot_(robot),
      incarnation_(incarnation),
      log_(std::move(log)),
      bus_(bus),
      mapping_(config.mapping, config.network.merge, config.network.outbox, config.network.sync,
               static_cast<double>(config.dds.team.bandwidth_bytes_per_s), robot, incarnation, config.common.team.robots,
               util::steadySeconds),
      checkpoint_file_(state_dir_, robot),
      peers_(robot, config.common.team.robots) {
  recover();
}

void GmmBackend::recover() {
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

void GmmBackend::onFrame(const sensor::DepthImage& image, const Eigen::Vector3d& position_W, std::uint64_t stamp_ns,
                         std::uint32_t tick) {
  const mapping::FrameStats stats = mapping_.onFrame(image, position_W, stamp_ns);
  log_->debug("frame {}: {} points, {} novel, {} matched, {} new components, {:.1f} ms", tick, stats.points_in,
              stats.novel, stats.matched, stats.new_components, 1000.0 * stats.timings.total_s);
}

std::vector<PlanningNode::TeamPlace> GmmBackend::exchange() {
  std::vector<PlanningNode::TeamPlace> places;
  if (!share_map_) return places;
  const double now = util::steadySeconds();
  for (const sharing::PeerReport& report : bus_.drainPeerReports()) {
    if (report.robot == 0 || report.robot > team_robots_) continue;
    peers_.record(report);
    mapping_.onPeerReport(report, now);
  }
  for (const DecodedDelta& decoded : bus_.drainMapDeltas()) {
    const sharing::MergeResult merged = mapping_.onRemote(decoded.delta, decoded.undecodable, now);
    // Where teammates' sensors were: places their bodies have been, for the planner's roadmap.
    for (const mapping::GaussianComponent& c : merged.new_components)
      places.push_back({static_cast<std::uint32_t>(c.id.value >> 32), c.id.counter(), c.origin_W.cast<double>()});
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
  return places;
}

bool GmmBackend::drainDone() const {
  const auto [count, digest] = mapping_.digest();
  return mapping_.outbox().empty() && peers_.agree(count, digest);
}

void GmmBackend::mark(const char* event, std::uint32_t tick) {
  if (!digest_trace_on_) return;
  if (!digest_trace_) {
    digest_trace_ = std::make_unique<sharing::DigestTrace>();
    const std::string path = state_dir_ + "/robot_" + std::to_string(robot_) + ".digests.csv";
    if (const std::optional<std::string> error = sharing::DigestTrace::open(path, *digest_trace_))
      log_->error("no digest trace: {}", *error);
  }
  const auto [count, digest] = mapping_.digest();
  const double wall_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  digest_trace_->record(wall_s, tick, incarnation_, event, count, mapping_.ownComponents(), digest);
}

void GmmBackend::checkpoint() {
  if (!share_map_) return;
  if (const std::optional<std::string> error = checkpoint_file_.save(mapping_.checkpoint())) {
    log_->error("checkpoint not written: {}", *error);
    return;
  }
  ++checkpoints_;
}

void GmmBackend::finish(int) {
  // The map deltas' writer is the bus's: the app flushes the bus.
  checkpoint();
  dump("final");
  logTotals();
}

void GmmBackend::dump(const std::string& tag) {
  if (run_dir_.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(run_dir_ + "/maps", ec);
  const std::string base = run_dir_ + "/maps/robot_" + std::to_string(robot_) + (tag == "final" ? "" : "_" + tag);
  const mapping::GmmFile::Result bin = mapping::GmmFile::save(base + ".gmm", mapping_.store());
  const mapping::GmmFile::Result ply = mapping::GmmFile::writePly(base + ".ply", mapping_.store());
  if (bin.ok && ply.ok) log_->info("map written: {}.gmm and .ply ({} components)", base, bin.components);
  else log_->error("map dump failed: {} {}", bin.message, ply.message);
}

void GmmBackend::logTotals() const {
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
}

void GmmBackend::fillTelemetry(msg::Telemetry& t, std::uint64_t view_rejects) const {
  const MappingTotals& m = mapping_.totals();
  const auto [count, digest] = mapping_.digest();
  t.components(static_cast<std::uint32_t>(count));
  t.own_components(static_cast<std::uint32_t>(mapping_.ownComponents()));
  t.map_bytes(static_cast<std::uint32_t>(mapping_.store().memoryBytes()));
  t.map_digest(digest);
  t.mapping_ms(static_cast<float>(m.last_mapping_ms));
  t.points_ms(static_cast<float>(1000.0 * m.last_timings.points_s));
  t.slide_ms(static_cast<float>(1000.0 * m.last_timings.slide_s));
  t.novelty_ms(static_cast<float>(1000.0 * m.last_timings.novelty_s));
  t.integrate_ms(static_cast<float>(1000.0 * m.last_timings.integrate_s));
  t.update_ms(static_cast<float>(1000.0 * m.last_timings.update_s));
  t.em_ms(static_cast<float>(1000.0 * m.last_timings.em_s));
  t.points_in(m.points_in);
  t.points_novel(m.points_novel);
  t.points_matched(m.points_matched);
  t.components_created(m.components_created);
  const dds::WriterStats map_stats = bus_.mapDeltaStats();
  t.map_delta_samples(map_stats.samples);
  t.map_delta_bytes(map_stats.payload_bytes);
  t.novel_points_bytes(m.novel_points_bytes);
  t.raw_depth_bytes(m.raw_depth_bytes);
  t.rejected_messages(static_cast<std::uint32_t>(m.rejected + view_rejects));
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
}

}  // namespace murmur::robot_agent
