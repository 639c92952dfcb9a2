#include "robot_agent/app/full_data_node.h"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/util/steady_clock.h"

namespace murmur::robot_agent {
namespace {

const char* rejectName(fulldata::PointReject reason) {
  for (const auto& [value, name] : fulldata::enumNames(fulldata::PointReject{}))
    if (value == reason) return name;
  return "unknown";
}

}  // namespace

FullDataNode::FullDataNode(const RobotAgentConfig& config, RobotBus& bus, std::uint16_t robot, std::uint16_t incarnation,
                           std::string run_dir, std::shared_ptr<spdlog::logger> log)
    : robot_(robot),
      incarnation_(incarnation),
      run_dir_(std::move(run_dir)),
      log_(std::move(log)),
      robot_bus_(bus),
      mapper_(config.experiment.full_data, config.mapping.points, config.mapping.grid, config.mapping.novelty, robot,
              incarnation, config.common.team.robots, static_cast<double>(config.dds.team.bandwidth_bytes_per_s)),
      bus_(bus.teamNode(), robot),
      peers_(robot, config.common.team.robots) {
  if (config.planning.planner.distance_source == planning::DistanceSource::kFrontiers)
    frontiers_ = std::make_unique<TeamFrontiers>(config.mapping.grid, config.planning, config.experiment.full_data.global);
  log_->info("full-data mapping (baseline E2/E4): global occupancy grid, novel points shared as PointDelta{}",
             frontiers_ ? "; frontiers of the team's map beyond the local grid (E4)" : "");
}

void FullDataNode::onFrame(const sensor::DepthImage& image, const Eigen::Vector3d& position_W, std::uint64_t stamp_ns,
                           std::uint32_t tick) {
  const fulldata::FullDataFrameStats stats = mapper_.onFrame(image, position_W, stamp_ns);
  log_->debug("frame {}: {} points, {} novel hits and {} novel misses shared in {} batches", tick, stats.points_in,
              stats.novel_hits, stats.novel_misses, stats.batches);
}

std::vector<PlanningNode::TeamPlace> FullDataNode::exchange() {
  for (const sharing::PeerReport& report : robot_bus_.drainPeerReports()) peers_.record(report);
  std::vector<PlanningNode::TeamPlace> places;
  for (const fulldata::PointBatch& batch : bus_.drain()) {
    const std::optional<fulldata::PointReject> reject = mapper_.onRemote(batch);
    if (!reject)
      places.push_back({(std::uint32_t{batch.robot} << 16) | batch.incarnation, batch.seq, batch.origin_W.cast<double>()});
    // Rejects are counted in telemetry; the log says so at most once a minute.
    if (reject && util::steadySeconds() - last_reject_log_s_ > 60.0) {
      log_->warn("rejected point batch {} from robot {} ({} total so far): {}", batch.seq, batch.robot,
                 mapper_.totals().rejected, rejectName(*reject));
      last_reject_log_s_ = util::steadySeconds();
    }
  }
  while (std::optional<fulldata::PointBatch> batch = mapper_.nextOutgoing(util::steadySeconds())) {
    if (!bus_.publish(*batch)) log_->error("could not publish point batch {} ({} points)", batch->seq, batch->size());
  }
  return places;
}

std::vector<Eigen::Vector3d> FullDataNode::frontiers(const PlanningNode& planner) {
  if (!frontiers_ || planner.searching()) return {};
  return frontiers_->centroids(mapper_.globalGrid(), planner);
}

void FullDataNode::fillTelemetry(msg::Telemetry& t, std::uint64_t view_rejects) const {
  const fulldata::FullDataTotals& f = mapper_.totals();
  t.frames(f.frames);
  t.points_in(f.points_in);
  t.points_novel(f.points_novel);
  t.novel_points_bytes(f.novel_points_bytes);
  t.raw_depth_bytes(f.raw_depth_bytes);
  t.rejected_messages(static_cast<std::uint32_t>(view_rejects + f.rejected));
  sharing::OwnerView own;  // no mixture: its own entry with nothing in it, as teammates expect one
  own.robot = robot_;
  own.incarnation = incarnation_;
  RobotBus::setTeamView(t, {own});
}

bool FullDataNode::drainDone() const {
  return mapper_.outbox().empty() && peers_.agree(0, 0);
}

void FullDataNode::finish(int flush_timeout_ms) {
  if (flush_timeout_ms > 0) bus_.flush(flush_timeout_ms);
  const std::string& run_dir = run_dir_;
  const fulldata::FullDataTotals& t = mapper_.totals();
  const dds::WriterStats sent = bus_.stats();
  nlohmann::json j;
  j["robot"] = robot_;
  j["frames"] = t.frames;
  j["points_in"] = t.points_in;
  j["points_shared"] = t.points_novel;
  j["batches_queued"] = t.batches_queued;
  j["batches_sent"] = sent.samples;
  j["payload_bytes_sent"] = sent.payload_bytes;
  j["batches_dropped"] = mapper_.outbox().dropped();
  j["remote_batches"] = t.remote_batches;
  j["remote_points"] = t.remote_points;
  nlohmann::json by_sender = nlohmann::json::object();
  for (const auto& [sender, points] : mapper_.remotePointsBySender()) by_sender[std::to_string(sender)] = points;
  j["remote_points_by_sender"] = by_sender;
  nlohmann::json rejects = nlohmann::json::object();
  for (const auto& [reason, name] : fulldata::enumNames(fulldata::PointReject{}))
    rejects[name] = mapper_.rejects()[static_cast<std::size_t>(reason)];
  j["rejected"] = t.rejected;
  j["rejects"] = rejects;
  j["unreachable_cells"] = t.unreachable_cells;
  j["global_blocks"] = mapper_.globalGrid().blockCount();
  j["global_bytes"] = mapper_.globalGrid().sizeBytes();
  j["global_known_cells"] = mapper_.globalGrid().observedCellCount();
  log_->info("full data: {} frames, {} own points shared in {} batches ({} B), {} teammates' points merged from {} batches, "
             "{} rejected; global grid {} known cells in {} blocks",
             t.frames, t.points_novel, sent.samples, sent.payload_bytes, t.remote_points, t.remote_batches, t.rejected,
             j["global_known_cells"].get<long long>(), j["global_blocks"].get<std::size_t>());
  if (run_dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(run_dir + "/fulldata", ec);
  std::ofstream out(run_dir + "/fulldata/robot_" + std::to_string(robot_) + ".json");
  out << j.dump(2) << "\n";
  if (!out) log_->error("could not write {}/fulldata/robot_{}.json", run_dir, robot_);
}

}  // namespace murmur::robot_agent
