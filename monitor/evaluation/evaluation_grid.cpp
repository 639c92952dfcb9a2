#include "monitor/evaluation/evaluation_grid.h"

#include <cassert>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <octomap/OcTree.h>

#include "monitor/evaluation/box_clip.h"

namespace murmur::monitor {

struct EvaluationGrid::Scratch {
  octomap::KeySet free_cells;      // cells crossed by some beam of the current frame
  octomap::KeySet occupied_cells;  // beam end cells of the current frame (they win over free)
  octomap::KeyRay ray;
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
    cell_count_ *= static_cast<std::size_t>(key_hi_[i] - key_lo_[i] + 1);
    cell_bounds_W_.min()[i] = tree_->keyToCoord(key_lo_[i]) - half;
    cell_bounds_W_.max()[i] = tree_->keyToCoord(key_hi_[i]) + half;
  }
  entropy_bits_ = static_cast<double>(cell_count_);
}

EvaluationGrid::~EvaluationGrid() = default;

bool EvaluationGrid::keyInBox(const octomap::OcTreeKey& key) const {
  for (unsigned i = 0; i < 3; ++i) {
    if (key[i] < key_lo_[i] || key[i] > key_hi_[i]) return false;
  }
  return true;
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
  const double eps = 1e-3 * config_.resolution_m;  // well above float rounding of the coordinates
  const Eigen::AlignedBox3d inner(cell_bounds_W_.min().array() + eps, cell_bounds_W_.max().array() - eps);
  const auto span = clipSegmentToBox(origin_W, end_W, inner);
  if (!span) {
    ++stats.outside_beams;
    return;
  }
  const Eigen::Vector3d a = origin_W + span->first * (end_W - origin_W);
  const Eigen::Vector3d b = origin_W + span->second * (end_W - origin_W);
  const bool clipped_end = span->second < 1.0;
  const octomap::point3d pa(static_cast<float>(a.x()), static_cast<float>(a.y()), static_cast<float>(a.z()));
  const octomap::point3d pb(static_cast<float>(b.x()), static_cast<float>(b.y()), static_cast<float>(b.z()));
  if (tree_->computeRayKeys(pa, pb, scratch_->ray)) {
    for (const octomap::OcTreeKey& key : scratch_->ray) {
      if (keyInBox(key)) scratch_->free_cells.insert(key);
    }
  }
  octomap::OcTreeKey end_key;
  const bool end_ok = tree_->coordToKeyChecked(pb, end_key) && keyInBox(end_key);
  if (hit && !clipped_end) {
    ++stats.hit_beams;
    if (end_ok) scratch_->occupied_cells.insert(end_key);
  } else {
    ++stats.free_beams;
    // computeRayKeys leaves out the end cell; a beam leaving the box did cross its last box cell.
    if (clipped_end && end_ok) scratch_->free_cells.insert(end_key);
  }
}

bool EvaluationGrid::applyUpdate(const octomap::OcTreeKey& key, bool occupied, FrameIntegrationStats& stats) {
  const octomap::OcTreeNode* node = tree_->search(key);
  float before_log_odds = 0.0F;
  if (node != nullptr) {
    before_log_odds = node->getLogOdds();
    // Already at the threshold in the update's direction: nothing changes (OctoMap's own early exit).
    if (occupied ? before_log_odds >= tree_->getClampingThresMaxLog()
                 : before_log_odds <= tree_->getClampingThresMinLog()) {
      return false;
    }
  }
  const double before_bits = node != nullptr ? cellEntropyBits(before_log_odds) : 1.0;
  const octomap::OcTreeNode* updated = tree_->updateNode(key, occupied);
  const double change_bits = cellEntropyBits(updated->getLogOdds()) - before_bits;
  entropy_bits_ += change_bits;
  stats.entropy_change_bits += change_bits;
  ++stats.updated_cells;
  return true;
}

FrameIntegrationStats EvaluationGrid::integrate(const DepthFrameView& frame) {
  FrameIntegrationStats stats;
  const bool valid = frame.width > 0 && frame.height > 0 && frame.fx > 0.0 && frame.fy > 0.0 &&
                     frame.max_range_m > 0.0 &&
                     frame.depth_mm.size() == static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height);
  if (!valid) return stats;
  const double range_depth_m =
      config_.max_depth_m > 0.0 ? std::min(config_.max_depth_m, frame.max_range_m) : frame.max_range_m;
  const double hit_cap_m = config_.max_depth_m > 0.0 ? config_.max_depth_m : frame.max_range_m;
  scratch_->free_cells.clear();
  scratch_->occupied_cells.clear();
  const Eigen::Vector3d origin_W = frame.T_W_C.translation();
  const Eigen::Matrix3d R_W_C = frame.T_W_C.linear();
  const int stride = config_.pixel_stride;
  for (int v = 0; v < frame.height; v += stride) {
    for (int u = 0; u < frame.width; u += stride) {
      const std::uint16_t d = frame.depth_mm[static_cast<std::size_t>(v) * static_cast<std::size_t>(frame.width) +
                                             static_cast<std::size_t>(u)];
      const Eigen::Vector3d ray_W =
          R_W_C * Eigen::Vector3d((u + 0.5 - frame.cx) / frame.fx, (v + 0.5 - frame.cy) / frame.fy, 1.0);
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
  for (const octomap::OcTreeKey& key : scratch_->occupied_cells) scratch_->free_cells.erase(key);
  for (const octomap::OcTreeKey& key : scratch_->free_cells) applyUpdate(key, false, stats);
  for (const octomap::OcTreeKey& key : scratch_->occupied_cells) applyUpdate(key, true, stats);
  return stats;
}

double EvaluationGrid::entropyBitsByLeafScan() const {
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
  tree_->writeBinaryConst(out);
  return out.str();
}

}  // namespace murmur::monitor
