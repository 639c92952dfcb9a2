#include "robot_agent/mapping/grid/occupancy_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "common/geometry/voxel_traversal.h"

namespace murmur::mapping {
namespace {

int toFixed(float log_odds) { return static_cast<int>(std::lround(log_odds * OccupancyGrid::kLogOddsScale)); }

int floorMod(int a, int n) {  // Euclidean: result in [0, n)
  const int r = a % n;
  return r < 0 ? r + n : r;
}

float binaryEntropyBits(double log_odds) {
  const double p = 1.0 / (1.0 + std::exp(-log_odds));
  if (p <= 0.0 || p >= 1.0) return 0.0F;
  return static_cast<float>(-(p * std::log2(p) + (1.0 - p) * std::log2(1.0 - p)));
}

// Applies a beam's log-odds to the cells it crosses, with clamping.
struct Update {
  std::int16_t* cells;
  int miss;
  int end_delta;
  int lo;
  int hi;

  void operator()(const geometry::CellStep<float>& s) const {
    std::int16_t& c = cells[s.index];
    const int v = c + (s.ends_here ? end_delta : miss);
    c = static_cast<std::int16_t>(v < lo ? lo : (v > hi ? hi : v));
  }
};

// As Update, but cells marked as holding an endpoint of this frame take no misses: a beam
// grazing a thin surface must not erase what the frame's other beams hit (OctoMap's
// insertPointCloud gives occupied cells of a scan the same precedence).
struct UpdateHitsFirst {
  std::int16_t* cells;
  const std::uint8_t* hit_marks;
  int miss;
  int end_delta;
  bool end_is_hit;
  int lo;
  int hi;

  void operator()(const geometry::CellStep<float>& s) const {
    const bool hit = s.ends_here && end_is_hit;
    if (!hit && hit_marks[s.index] != 0) return;
    std::int16_t& c = cells[s.index];
    const int v = c + (s.ends_here ? end_delta : miss);
    c = static_cast<std::int16_t>(v < lo ? lo : (v > hi ? hi : v));
  }
};

// Sums the entropy reduction the beam would cause, without writing.
struct EntropyReduction {
  const std::int16_t* cells;
  const OccupancyGrid* grid;
  int miss;
  int end_delta;
  int lo;
  int hi;
  BeamEntropyChange change;

  void operator()(const geometry::CellStep<float>& s) {
    const bool at_end = s.ends_here;
    const int before = cells[s.index];
    const int sum = before + (at_end ? end_delta : miss);
    const int after = sum < lo ? lo : (sum > hi ? hi : sum);
    const float delta = grid->entropyOfRaw(before) - grid->entropyOfRaw(after);
    change.total_bits += delta;
    if (!at_end || end_delta == miss) change.free_space_bits += delta;
  }
};

constexpr std::uint8_t kHitMark = 1;      // the cell holds one of the frame's returns
constexpr std::uint8_t kTouchedMark = 2;  // changed by the frame; before_ holds its value before it

// UpdateHitsFirst and EntropyReduction in one visit: the change this beam alone would cause on
// the cell as it was before the frame (before_ once the frame changed it), then the update.
struct UpdateAndMeasure {
  std::int16_t* cells;
  std::uint8_t* marks;
  std::int16_t* before;
  std::vector<std::size_t>* marked;
  const float* entropy;  // binary entropy per fixed-point log-odds, entropy[q - lo]
  int miss;
  int end_delta;
  bool end_is_hit;
  int lo;
  int hi;
  BeamEntropyChange change;

  void operator()(const geometry::CellStep<float>& s) {
    const std::size_t index = s.index;
    const bool at_end = s.ends_here;
    const std::uint8_t m = marks[index];
    const int now = cells[index];
    const int pre = (m & kTouchedMark) != 0 ? before[index] : now;
    const int step = at_end ? end_delta : miss;
    const int sum = pre + step;
    const int pre_after = sum < lo ? lo : (sum > hi ? hi : sum);
    const float delta = entropy[pre - lo] - entropy[pre_after - lo];
    change.total_bits += delta;
    if (!at_end || end_delta == miss) change.free_space_bits += delta;
    if (!(at_end && end_is_hit) && (m & kHitMark) != 0) return;
    const int v = now + step;
    const int after = v < lo ? lo : (v > hi ? hi : v);
    if (after == now) return;
    if ((m & kTouchedMark) == 0) {
      before[index] = static_cast<std::int16_t>(now);
      marks[index] = static_cast<std::uint8_t>(m | kTouchedMark);
      if (m == 0) marked->push_back(index);  // hit cells are listed already
    }
    cells[index] = static_cast<std::int16_t>(after);
  }
};

}  // namespace

void OccupancyGrid::Config::validate(config::Issues& issues) const {
  issues.check(resolution_m > 0.0F && std::isfinite(resolution_m), "resolution_m", "must be > 0");
  issues.check(size_x_cells > 0 && size_x_cells <= 4096, "size_x_cells", "must be in [1, 4096]");
  issues.check(size_y_cells > 0 && size_y_cells <= 4096, "size_y_cells", "must be in [1, 4096]");
  issues.check(size_z_cells > 0 && size_z_cells <= 4096, "size_z_cells", "must be in [1, 4096]");
  issues.check(static_cast<long long>(size_x_cells) * size_y_cells * size_z_cells <= (1LL << 31), "size_z_cells",
               "box must hold at most 2^31 cells");
  issues.check(hit_log_odds > 0.0F, "hit_log_odds", "must be > 0");
  issues.check(miss_log_odds < 0.0F, "miss_log_odds", "must be < 0");
  issues.check(min_log_odds < 0.0F && min_log_odds >= -30.0F, "min_log_odds", "must be in [-30, 0)");
  issues.check(max_log_odds > 0.0F && max_log_odds <= 30.0F, "max_log_odds", "must be in (0, 30]");
}

OccupancyGrid::OccupancyGrid(const Config& config, const Eigen::Vector3f& center_W)
    : config_(config),
      size_(config.size_x_cells, config.size_y_cells, config.size_z_cells),
      hit_q_(toFixed(config.hit_log_odds)),
      miss_q_(toFixed(config.miss_log_odds)),
      min_q_(toFixed(config.min_log_odds)),
      max_q_(toFixed(config.max_log_odds)) {
  [[maybe_unused]] config::Issues issues;
  config.validate(issues);
  assert(issues.empty() && "invalid OccupancyGrid::Config");
  cells_.assign(static_cast<std::size_t>(size_.x()) * size_.y() * size_.z(), 0);
  entropy_bits_.resize(static_cast<std::size_t>(max_q_ - min_q_ + 1));
  for (int q = min_q_; q <= max_q_; ++q) {
    entropy_bits_[static_cast<std::size_t>(q - min_q_)] = binaryEntropyBits(q / static_cast<double>(kLogOddsScale));
  }
  box_ = boxCenteredOn(center_W);
}

Eigen::Vector3i OccupancyGrid::cellOf(const Eigen::Vector3f& p_W) const {
  const float inv = 1.0F / config_.resolution_m;
  return Eigen::Vector3i(static_cast<int>(std::floor(p_W.x() * inv)), static_cast<int>(std::floor(p_W.y() * inv)),
                         static_cast<int>(std::floor(p_W.z() * inv)));
}

Eigen::Vector3f OccupancyGrid::cellCenter(const Eigen::Vector3i& cell) const {
  return (cell.cast<float>().array() + 0.5F).matrix() * config_.resolution_m;
}

geometry::CellBox OccupancyGrid::boxCenteredOn(const Eigen::Vector3f& center_W) const {
  const Eigen::Vector3i min = cellOf(center_W) - size_ / 2;
  return geometry::CellBox{min, min + size_};
}

ExposedSlabs OccupancyGrid::moveTo(const Eigen::Vector3f& center_W) { return shiftTo(boxCenteredOn(center_W).min); }

ExposedSlabs OccupancyGrid::shiftTo(const Eigen::Vector3i& new_min) {
  ExposedSlabs out;
  const geometry::CellBox old_box = box_;
  const geometry::CellBox new_box{new_min, new_min + size_};
  box_ = new_box;
  if (new_min == old_box.min) return out;
  if (old_box.intersect(new_box).empty()) {
    clear();
    out.boxes[0] = new_box;
    out.count = 1;
    return out;
  }
  // Peel the new box axis by axis: the part outside the old box on x, then on y within the
  // x-overlap, then on z within the xy-overlap. The pieces are disjoint and cover B_new \ B_old.
  geometry::CellBox rest = new_box;
  for (int axis = 0; axis < 3; ++axis) {
    geometry::CellBox slab = rest;
    if (new_min[axis] > old_box.min[axis]) {
      slab.min[axis] = old_box.max[axis];
      rest.max[axis] = old_box.max[axis];
    } else if (new_min[axis] < old_box.min[axis]) {
      slab.max[axis] = old_box.min[axis];
      rest.min[axis] = old_box.min[axis];
    } else {
      continue;
    }
    clearBox(slab);
    out.boxes[static_cast<std::size_t>(out.count++)] = slab;
  }
  return out;
}

void OccupancyGrid::clear() { std::fill(cells_.begin(), cells_.end(), std::int16_t{0}); }

void OccupancyGrid::clearBox(const geometry::CellBox& cells) {
  for (int z = cells.min.z(); z < cells.max.z(); ++z) {
    for (int y = cells.min.y(); y < cells.max.y(); ++y) {
      const std::size_t row = storageIndex(Eigen::Vector3i(0, y, z));
      for (int x = cells.min.x(); x < cells.max.x(); ++x) cells_[row + static_cast<std::size_t>(floorMod(x, size_.x()))] = 0;
    }
  }
}

std::size_t OccupancyGrid::storageIndex(const Eigen::Vector3i& cell) const {
  const auto x = static_cast<std::size_t>(floorMod(cell.x(), size_.x()));
  const auto y = static_cast<std::size_t>(floorMod(cell.y(), size_.y()));
  const auto z = static_cast<std::size_t>(floorMod(cell.z(), size_.z()));
  return (z * static_cast<std::size_t>(size_.y()) + y) * static_cast<std::size_t>(size_.x()) + x;
}

bool OccupancyGrid::integrateBeam(const Eigen::Vector3f& origin_W, const Eigen::Vector3f& end_W, bool in_range) {
  return integrateClipped(origin_W, end_W, in_range, box_);
}

bool OccupancyGrid::integrateBeam(const Eigen::Vector3f& origin_W, const Eigen::Vector3f& end_W, bool in_range,
                                  const geometry::CellBox& restrict_to) {
  const geometry::CellBox keep = restrict_to.intersect(box_);
  // Walk only the part of the beam inside `keep` (Fig. 3). Crossing times depend on the
  // segment alone (common/geometry/voxel_traversal.h), so these are the cells the whole-box walk would give
  // there, up to the measure-zero entry cases documented with traverseSegment.
  const Update update{cells_.data(), miss_q_, in_range ? hit_q_ : miss_q_, min_q_, max_q_};
  return geometry::traverseSegment(origin_W, end_W, config_.resolution_m, keep, size_, update);
}

bool OccupancyGrid::integrateClipped(const Eigen::Vector3f& origin_W, const Eigen::Vector3f& end_W, bool in_range,
                                     const geometry::CellBox& clip) {
  const Update update{cells_.data(), miss_q_, in_range ? hit_q_ : miss_q_, min_q_, max_q_};
  return geometry::traverseSegment(origin_W, end_W, config_.resolution_m, clip, size_, update);
}

void OccupancyGrid::markHits(const BeamBatch& beams) {
  if (hit_marks_.size() != cells_.size()) hit_marks_.assign(cells_.size(), 0);
  marked_.clear();
  for (std::size_t i = 0; i < beams.ends_W.size(); ++i) {
    if (beams.in_range[i] == 0 || (!beams.protects.empty() && beams.protects[i] == 0)) continue;
    const Eigen::Vector3i cell = cellOf(beams.ends_W[i]);
    if (!box_.contains(cell)) continue;
    const std::size_t index = storageIndex(cell);
    if (hit_marks_[index] == 0) {
      hit_marks_[index] = kHitMark;
      marked_.push_back(index);
    }
  }
}

void OccupancyGrid::clearMarks() {
  for (const std::size_t index : marked_) hit_marks_[index] = 0;
  marked_.clear();
}

void OccupancyGrid::integrate(const BeamBatch& beams) { integrate(beams, box_); }

std::size_t OccupancyGrid::integrate(const BeamBatch& beams, const geometry::CellBox& restrict_to, std::size_t walk_from) {
  assert(beams.in_range.size() == beams.ends_W.size());
  const geometry::CellBox keep = restrict_to.intersect(box_);
  if (keep.empty() || walk_from >= beams.size()) return 0;
  // Pass 1 marks the cells holding the batch's returns; pass 2 walks the beams (only the part
  // inside `keep`, as integrateBeam), misses skipping the marked cells; then the marks are
  // cleared (only the cells set).
  markHits(beams);
  std::size_t met = 0;
  for (std::size_t i = walk_from; i < beams.ends_W.size(); ++i) {
    const bool in_range = beams.in_range[i] != 0;
    const UpdateHitsFirst update{cells_.data(), hit_marks_.data(), miss_q_, in_range ? hit_q_ : miss_q_, in_range,
                                 min_q_, max_q_};
    met += geometry::traverseSegment(beams.origin_W, beams.ends_W[i], config_.resolution_m, keep, size_, update) ? 1 : 0;
  }
  clearMarks();
  return met;
}

void OccupancyGrid::integrateWithChanges(const BeamBatch& beams, std::vector<BeamEntropyChange>& changes) {
  assert(beams.in_range.size() == beams.ends_W.size());
  // As integrate(), with the same walk (same segment, box and buffer: the same cells) measuring
  // each beam against the pre-frame grid: a cell's first change of the frame saves its old value.
  markHits(beams);
  if (before_.size() != cells_.size()) before_.assign(cells_.size(), 0);
  changes.resize(beams.ends_W.size());
  for (std::size_t i = 0; i < beams.ends_W.size(); ++i) {
    const bool in_range = beams.in_range[i] != 0;
    UpdateAndMeasure visit{cells_.data(), hit_marks_.data(), before_.data(), &marked_, entropy_bits_.data(),
                           miss_q_, in_range ? hit_q_ : miss_q_, in_range, min_q_, max_q_, {}};
    geometry::traverseSegment(beams.origin_W, beams.ends_W[i], config_.resolution_m, box_, size_, visit);
    changes[i] = visit.change;
  }
  clearMarks();
}

BeamEntropyChange OccupancyGrid::beamEntropyChange(const Eigen::Vector3f& origin_W, const Eigen::Vector3f& end_W,
                                                   bool in_range) const {
  EntropyReduction e{cells_.data(), this, miss_q_, in_range ? hit_q_ : miss_q_, min_q_, max_q_, {}};
  geometry::traverseSegment(origin_W, end_W, config_.resolution_m, box_, size_, e);
  return e.change;
}

std::int16_t OccupancyGrid::rawLogOdds(const Eigen::Vector3i& cell) const {
  if (!box_.contains(cell)) return 0;
  return cells_[storageIndex(cell)];
}

float OccupancyGrid::probability(const Eigen::Vector3i& cell) const {
  return 1.0F / (1.0F + std::exp(-logOdds(cell)));
}

float OccupancyGrid::entropyBits(const Eigen::Vector3i& cell) const { return entropyOfRaw(rawLogOdds(cell)); }

double OccupancyGrid::totalEntropyBits() const {
  double sum = 0.0;
  for (const std::int16_t q : cells_) sum += entropyOfRaw(q);
  return sum;
}

long long OccupancyGrid::observedCellCount() const {
  return static_cast<long long>(std::count_if(cells_.begin(), cells_.end(), [](std::int16_t q) { return q != 0; }));
}

}  // namespace murmur::mapping
