#include "monitor/evaluation/evaluation_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include <octomap/OcTree.h>

#include "monitor/evaluation/box_clip.h"
#include "monitor/evaluation/cell_ray.h"

namespace murmur::monitor {

struct EvaluationGrid::Scratch {
  std::vector<std::size_t> free_cells;      // cell indices crossed by a beam this frame
  std::vector<std::size_t> occupied_cells;  // cell indices ending a beam this frame
  std::vector<std::uint32_t> newly_known;   // cells first updated this frame
};

double binaryEntropyBits(double p) {
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -(p * std::log2(p) + (1.0 - p) * std::log2(1.0 - p));
}

void EvaluationGrid::Config::validate(murmur::config::Issues& issues) const {
  issues.check(resolution_m > 0.0, "resolution_m", "must be > 0");
  issues.check(pixel_stride >= 1, "pixel_stride", "must be >= 1");
  issues.check(max_depth_m >= 0.0, "max_depth_m", "must be >= 0 (0: the frame's max range)");
  issues.check(prob_hit > 0.5 && prob_hit < 1.0, "prob_hit", "must be in (0.5, 1)");
  issues.check(prob_miss > 0.0 && prob_miss < 0.5, "prob_miss", "must be in (0, 0.5)");
  issues.check(clamp_min > 0.0 && clamp_min < 0.5, "clamp_min", "must be in (0, 0.5)");
  issues.check(clamp_max > 0.5 && clamp_max < 1.0, "clamp_max", "must be in (0.5, 1)");
}

namespace {

const EvaluationGrid::Config& checked(const EvaluationGrid::Config& config, const Eigen::AlignedBox3d& bounds_W) {
  murmur::config::Issues issues;
  config.validate(issues);
  if (!issues.empty() || bounds_W.isEmpty()) std::abort();  // contract: callers validate first
  // Too many cells for 32-bit change lists (and ~4 GB per byte per cell): not an evaluation grid.
  if ((bounds_W.sizes() / config.resolution_m).prod() > 0.5 * std::numeric_limits<std::uint32_t>::max()) std::abort();
  return config;
}

}  // namespace

EvaluationGrid::EvaluationGrid(const Eigen::AlignedBox3d& bounds_W, const Config& config)
    : config_(checked(config, bounds_W)), tree_(std::make_unique<octomap::OcTree>(config.resolution_m)),
      scratch_(std::make_unique<Scratch>()) {
  tree_->setProbHit(config.prob_hit);
  tree_->setProbMiss(config.prob_miss);
  tree_->setClampingThresMin(config.clamp_min);
  tree_->setClampingThresMax(config.clamp_max);
  const Eigen::Vector3d lo = bounds_W.min();
  const Eigen::Vector3d hi = bounds_W.max();
  if (!tree_->coordToKeyChecked(lo.x(), lo.y(), lo.z(), key_lo_) ||
      !tree_->coordToKeyChecked(hi.x(), hi.y(), hi.z(), key_hi_)) {
    std::abort();  // box beyond OctoMap's 16-bit key range at this resolution
  }
  const double half = 0.5 * config.resolution_m;
  cell_count_ = 1;
  for (unsigned i = 0; i < 3; ++i) {
    dims_[i] = key_hi_[i] - key_lo_[i] + 1;
    cell_count_ *= static_cast<std::size_t>(dims_[i]);
    cell_bounds_W_.min()[i] = tree_->keyToCoord(key_lo_[i]) - half;
    cell_bounds_W_.max()[i] = tree_->keyToCoord(key_hi_[i]) + half;
  }
  entropy_bits_ = static_cast<double>(cell_count_);
  clamp_min_log_ = tree_->getClampingThresMinLog();
  clamp_max_log_ = tree_->getClampingThresMaxLog();
  hit_log_ = tree_->getProbHitLog();
  miss_log_ = tree_->getProbMissLog();
  log_odds_.assign(cell_count_, 0.0F);
  clamp_state_.assign(cell_count_, kNotClamped);
  frame_mark_.assign(cell_count_, 0);
}

EvaluationGrid::~EvaluationGrid() = default;

octomap::OcTreeKey EvaluationGrid::keyOf(std::size_t index) const {
  const auto nx = static_cast<std::size_t>(dims_[0]);
  const auto ny = static_cast<std::size_t>(dims_[1]);
  return octomap::OcTreeKey(static_cast<octomap::key_type>(key_lo_[0] + index % nx),
                            static_cast<octomap::key_type>(key_lo_[1] + (index / nx) % ny),
                            static_cast<octomap::key_type>(key_lo_[2] + index / (nx * ny)));
}

void EvaluationGrid::markFree(std::size_t index) {
  // A free-clamped cell stays as it is under a miss (OctoMap's own early exit): skip it first, it
  // is most cells of most beams, and the one-byte state keeps the walk in cache.
  if ((clamp_state_[index] & kClampBits) == kAtMin) return;
  std::uint16_t& mark = frame_mark_[index];
  if (mark == free_tag_ || mark == free_tag_ + 1) return;  // already listed this frame
  mark = free_tag_;
  scratch_->free_cells.push_back(index);
}

void EvaluationGrid::markOccupied(std::size_t index) {
  std::uint16_t& mark = frame_mark_[index];
  if (mark == free_tag_ + 1) return;
  mark = static_cast<std::uint16_t>(free_tag_ + 1);  // wins over a free listing of the same frame
  if ((clamp_state_[index] & kClampBits) == kAtMax) return;
  scratch_->occupied_cells.push_back(index);
}

double EvaluationGrid::cellEntropyBits(float log_odds) const {
  if (config_.clamped_cells_certain &&
      (log_odds <= tree_->getClampingThresMinLog() || log_odds >= tree_->getClampingThresMaxLog())) {
    return 0.0;
  }
  return binaryEntropyBits(1.0 / (1.0 + std::exp(-static_cast<double>(log_odds))));
}

void EvaluationGrid::collectBeam(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& end_W, bool hit,
                                 FrameIntegrationStats& stats) {
  // Clip to the cell-aligned box, shrunk by a hair so that clipped end points fall into box cells.
  const double eps = 1e-3 * config_.resolution_m;
  const Eigen::AlignedBox3d inner(cell_bounds_W_.min().array() + eps, cell_bounds_W_.max().array() - eps);
  const auto span = clipSegmentToBox(origin_W, end_W, inner);
  if (!span) {
    ++stats.outside_beams;
    return;
  }
  const double to_cells = 1.0 / config_.resolution_m;
  const Eigen::Vector3d a = (origin_W + span->first * (end_W - origin_W) - cell_bounds_W_.min()) * to_cells;
  const Eigen::Vector3d b = (origin_W + span->second * (end_W - origin_W) - cell_bounds_W_.min()) * to_cells;
  const bool clipped_end = span->second < 1.0;
  // Our own DDA over the box's cells (the same cells as OctoMap's computeRayKeys, tested against it)
  // writes straight into the dense tags: the ray walk is most of the cost of a frame.
  const std::size_t end_index = traverseCells(a, b, dims_, [this](std::size_t index) { markFree(index); });
  if (hit && !clipped_end) {
    ++stats.hit_beams;
    markOccupied(end_index);
  } else {
    ++stats.free_beams;
    // The end cell is left out of the walk; a beam leaving the box did cross its last box cell.
    if (clipped_end) markFree(end_index);
  }
}

void EvaluationGrid::applyUpdate(std::size_t index, bool occupied, FrameIntegrationStats& stats) {
  float& log_odds = log_odds_[index];
  const double before_bits = cellEntropyBits(log_odds);  // unknown: log-odds 0, one bit
  std::uint8_t& state = clamp_state_[index];
  if (config_.live_tree) {
    log_odds = tree_->updateNode(keyOf(index), occupied)->getLogOdds();
  } else {
    // OctoMap's updateNode on the mirror: its early exit (already clamped in the update's
    // direction) was taken by markFree/markOccupied; then updateNodeLogOdds: add in float, clamp.
    // A new leaf starts at 0, an expanded pruned leaf at its parent's value: the mirror's value.
    float v = log_odds + (occupied ? hit_log_ : miss_log_);
    if (v < clamp_min_log_) v = clamp_min_log_;
    else if (v > clamp_max_log_) v = clamp_max_log_;
    log_odds = v;
    if ((state & kPendingBit) == 0) pending_.push_back(static_cast<std::uint32_t>(index));
    state = static_cast<std::uint8_t>(state | kPendingBit);
  }
  const std::uint8_t clamp = log_odds <= clamp_min_log_ ? kAtMin : (log_odds >= clamp_max_log_ ? kAtMax : kNotClamped);
  if ((state & kKnownBit) == 0) scratch_->newly_known.push_back(static_cast<std::uint32_t>(index));
  state = static_cast<std::uint8_t>((state & kPendingBit) | kKnownBit | clamp);
  const double change_bits = cellEntropyBits(log_odds) - before_bits;
  entropy_bits_ += change_bits;
  stats.entropy_change_bits += change_bits;
  ++stats.updated_cells;
}

void EvaluationGrid::syncTree() const {
  if (pending_.empty()) return;
  // Lazy writes, then inner nodes and a full prune: the same leaves and the same fully pruned
  // tree as non-lazy per-frame updates (which prune along every updated path).
  for (const std::uint32_t index : pending_) {
    tree_->setNodeValue(keyOf(index), log_odds_[index], /*lazy_eval=*/true);
    clamp_state_[index] = static_cast<std::uint8_t>(clamp_state_[index] & ~kPendingBit);
  }
  pending_.clear();
  tree_->updateInnerOccupancy();
  tree_->prune();
}

std::span<const std::uint32_t> EvaluationGrid::newlyKnownCells() const { return scratch_->newly_known; }

const octomap::OcTree& EvaluationGrid::tree() const {
  syncTree();
  return *tree_;
}

FrameIntegrationStats EvaluationGrid::integrate(const sensor::DepthImage& frame) {
  FrameIntegrationStats stats;
  scratch_->newly_known.clear();
  if (!frame.valid()) return stats;
  const sensor::PinholeCamera& camera = frame.camera;
  const double range_depth_m =
      config_.max_depth_m > 0.0 ? std::min(config_.max_depth_m, camera.max_range_m) : camera.max_range_m;
  const double hit_cap_m = config_.max_depth_m > 0.0 ? config_.max_depth_m : camera.max_range_m;
  scratch_->free_cells.clear();
  scratch_->occupied_cells.clear();
  if (free_tag_ >= 0xFFFD) {  // tags about to wrap: forget old tags once every 32767 frames
    std::fill(frame_mark_.begin(), frame_mark_.end(), std::uint16_t{0});
    free_tag_ = 0;
  }
  free_tag_ = static_cast<std::uint16_t>(free_tag_ + 2);
  const Eigen::Vector3d origin_W = frame.T_W_C.translation();
  const Eigen::Matrix3d R_W_C = frame.T_W_C.linear();
  const int stride = config_.pixel_stride;
  for (int v = 0; v < camera.height; v += stride) {
    for (int u = 0; u < camera.width; u += stride) {
      const std::uint16_t d = frame.at(u, v);
      const Eigen::Vector3d ray_W = R_W_C * camera.ray_C(u, v);
      ++stats.beams;
      double depth_m = 0.0;
      bool hit = false;
      if (d == 0) {
        if (!config_.integrate_no_return) {
          ++stats.outside_beams;
          continue;
        }
        depth_m = range_depth_m;
      } else {
        depth_m = 1e-3 * d;
        hit = depth_m <= hit_cap_m;
        if (!hit) depth_m = hit_cap_m;
      }
      collectBeam(origin_W, origin_W + depth_m * ray_W, hit, stats);
    }
  }
  // As in OctoMap's insertPointCloud: a cell that ends some beam of the frame is occupied even if
  // another beam of the same frame passes through it.
  for (const std::size_t index : scratch_->free_cells) {
    if (frame_mark_[index] == free_tag_) applyUpdate(index, false, stats);  // else occupied this frame
  }
  for (const std::size_t index : scratch_->occupied_cells) applyUpdate(index, true, stats);
  return stats;
}

double EvaluationGrid::entropyBitsByLeafScan() const {
  syncTree();
  const unsigned depth = tree_->getTreeDepth();
  double bits = 0.0;
  std::size_t known = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    const std::size_t side = std::size_t{1} << (depth - it.getDepth());
    const std::size_t cells = side * side * side;
    known += cells;
    bits += static_cast<double>(cells) * cellEntropyBits(it->getLogOdds());
  }
  assert(known <= cell_count_);
  return bits + static_cast<double>(cell_count_ - known);
}

std::size_t EvaluationGrid::knownCellCount() const {
  syncTree();
  const unsigned depth = tree_->getTreeDepth();
  std::size_t known = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    const std::size_t side = std::size_t{1} << (depth - it.getDepth());
    known += side * side * side;
  }
  return known;
}

std::string EvaluationGrid::toBinaryBt() const {
  std::ostringstream out(std::ios::binary);
  syncTree();
  tree_->writeBinaryConst(out);
  return out.str();
}

}  // namespace murmur::monitor
