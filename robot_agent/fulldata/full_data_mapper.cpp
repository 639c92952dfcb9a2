#include "robot_agent/fulldata/full_data_mapper.h"

#include <algorithm>
#include <cmath>

namespace murmur::fulldata {

void FullDataMapper::Config::validate(config::Issues& issues) const {
  issues.nested("global", global);
  issues.nested("outbox", outbox);
  issues.check(max_points_per_batch >= 1 && max_points_per_batch <= 65536, "max_points_per_batch", "must be in [1, 65536]");
  issues.check(max_points_received >= 1, "max_points_received", "must be >= 1");
  issues.check(max_beam_length_m > 0.0 && std::isfinite(max_beam_length_m), "max_beam_length_m", "must be > 0");
}

FullDataMapper::FullDataMapper(const Config& config, const mapping::DepthToPoints::Config& points,
                               const mapping::OccupancyGrid::Config& grid, const mapping::NoveltyFilter::Config& novelty,
                               std::uint16_t robot, std::uint16_t incarnation, int team_size, double link_bytes_per_s)
    : config_(config),
      robot_(robot),
      incarnation_(incarnation),
      team_size_(team_size),
      to_points_(points),
      novelty_(novelty),
      global_(grid, config.global),
      cut_(grid),
      outbox_(config.outbox, link_bytes_per_s) {}

FullDataFrameStats FullDataMapper::onFrame(const sensor::DepthImage& image, const Eigen::Vector3d& robot_position_W,
                                           std::uint64_t stamp_ns) {
  FullDataFrameStats stats;
  ++totals_.frames;
  totals_.raw_depth_bytes += static_cast<std::uint64_t>(std::max(0, image.camera.width)) *
                             static_cast<std::uint64_t>(std::max(0, image.camera.height)) * sizeof(std::uint16_t);
  stats.cut = cut_.moveTo(robot_position_W.cast<float>(), global_);
  totals_.unreachable_cells += static_cast<std::uint64_t>(stats.cut.unreachable);
  if (to_points_.convert(image, cloud_) != mapping::DepthToPoints::Status::kOk) {
    ++totals_.bad_frames;
    stats.ok = false;
    return stats;
  }
  stats.points_in = cloud_.size();
  totals_.points_in += cloud_.size();
  const mapping::BeamBatch beams{cloud_.origin_W, cloud_.points_W, cloud_.in_range};
  // Novelty against the local grid before the frame: it already holds the team's points,
  // so what a teammate has shared is not sent again (the paper's E2 shares novel points).
  const mapping::NoveltyFilter::Result novel = novelty_.evaluate(cut_.grid(), beams);
  global_.integrate(beams);
  cut_.integrate(beams);
  const std::size_t before = totals_.batches_queued;
  for (const std::uint32_t i : novel.novel) (cloud_.in_range[i] != 0 ? stats.novel_hits : stats.novel_misses) += 1;
  queueNovel(novel.novel, stamp_ns);
  stats.batches = totals_.batches_queued - before;
  return stats;
}

void FullDataMapper::queueNovel(const std::vector<std::uint32_t>& novel, std::uint64_t stamp_ns) {
  PointBatch batch;
  const auto flush = [&] {
    if (batch.size() == 0) return;
    totals_.points_novel += batch.size();
    totals_.novel_points_bytes += batch.payloadBytes();
    ++totals_.batches_queued;
    outbox_.push(std::move(batch));
    batch = PointBatch{};
  };
  for (const std::uint32_t i : novel) {
    if (batch.size() == 0) {
      batch.robot = robot_;
      batch.incarnation = incarnation_;
      batch.seq = ++seq_;
      batch.stamp_ns = stamp_ns;
      batch.origin_W = cloud_.origin_W;
    }
    if (cloud_.in_range[i] != 0) batch.hits_W.push_back(cloud_.points_W[i]);
    else if (config_.share_misses) batch.misses_W.push_back(cloud_.points_W[i]);
    if (static_cast<int>(batch.size()) >= config_.max_points_per_batch) flush();
  }
  flush();
}

std::optional<PointReject> FullDataMapper::check(const PointBatch& batch) const {
  if (batch.robot == 0 || batch.robot == robot_ || static_cast<int>(batch.robot) > team_size_) return PointReject::kBadSender;
  if (static_cast<long long>(batch.size()) > config_.max_points_received) return PointReject::kTooLarge;
  const geometry::CellBox& bounds = global_.bounds();
  const auto inside = [&](const Eigen::Vector3f& p) { return bounds.contains(global_.cellOf(p)); };
  if (!batch.origin_W.allFinite()) return PointReject::kNonFinite;
  if (!inside(batch.origin_W)) return PointReject::kOutOfBounds;
  const float max_length = static_cast<float>(config_.max_beam_length_m);
  for (const std::vector<Eigen::Vector3f>* points : {&batch.hits_W, &batch.misses_W})
    for (const Eigen::Vector3f& p : *points) {
      if (!p.allFinite()) return PointReject::kNonFinite;
      if ((p - batch.origin_W).norm() > max_length) return PointReject::kTooLong;
    }
  return std::nullopt;
}

std::optional<PointReject> FullDataMapper::onRemote(const PointBatch& batch) {
  if (const std::optional<PointReject> reject = check(batch)) {
    ++totals_.rejected;
    ++rejects_[static_cast<std::size_t>(*reject)];
    return reject;
  }
  remote_beams_.assign(batch);
  const mapping::BeamBatch beams = remote_beams_.view(batch.origin_W);
  global_.integrate(beams);
  cut_.integrate(beams);
  ++totals_.remote_batches;
  totals_.remote_points += batch.size();
  by_sender_[batch.robot] += batch.size();
  return std::nullopt;
}

}  // namespace murmur::fulldata
