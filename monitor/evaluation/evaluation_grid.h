#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/config/config_issues.h"
#include "common/sensor/depth_image.h"
#include "monitor/evaluation/cell_lattice.h"

#include <octomap/OcTreeKey.h>

namespace octomap {
class OcTree;
}

namespace murmur::monitor {

/// What one integrate() call did (for telemetry; no logging in the core).
struct FrameIntegrationStats {
  std::size_t beams = 0;           ///< beams cast (after the pixel stride)
  std::size_t hit_beams = 0;       ///< beams ending in an occupied cell inside the box
  std::size_t free_beams = 0;      ///< other beams entering the box (no return, beyond range, leaving the box)
  std::size_t outside_beams = 0;   ///< beams that never enter the box (or skipped no-returns)
  std::size_t updated_cells = 0;   ///< distinct cells whose log-odds changed
  double entropy_change_bits = 0.0;  ///< entropy after minus before (<= 0 when the map gains certainty)
};

/// Independent evaluation occupancy grid (paper Sec. VI): an OctoMap OcTree restricted to the
/// world's bounding box, fed with depth frames and their true poses, never with the robots' maps.
/// Keeps the Shannon entropy of every box cell as a running sum updated from the changed cells, so
/// entropyBits() is O(1). The log-odds live in a dense mirror updated with OctoMap's own float
/// arithmetic; the tree is brought up to date from the cells changed since it was last read
/// (bit-identical to updating it per frame, Config::live_tree, which costs ~40 % of a frame).
/// Memory: the tree plus 11 bytes per box cell (the mirror, a per-frame tag, a change list; 80 MB
/// for 100 x 60 x 12 m at 0.1 m). Not thread-safe, not even the const readers (the tree is
/// built lazily): one instance per monitor, called from one thread.
class EvaluationGrid {
 public:
  struct Config {
    double resolution_m = 0.1;       ///< cell edge
    int pixel_stride = 2;            ///< use every n-th pixel in u and in v
    double max_depth_m = 0.0;        ///< cap on the depth z used; <= 0: the frame's max_range_m
    bool integrate_no_return = true;  ///< no-return beams clear free space up to the (capped) max range
    double prob_hit = 0.97;          ///< occupancy probability of a hit update (true poses, noise-free: decisive)
    double prob_miss = 0.12;         ///< occupancy probability of a pass-through (miss) update
    double clamp_min = 0.12;         ///< lower clamping threshold of the occupancy probability
    double clamp_max = 0.97;         ///< upper clamping threshold
    bool clamped_cells_certain = true;  ///< cells at a clamping threshold count 0 bits (else their binary entropy)
    bool live_tree = false;  ///< update the OcTree cell by cell per frame (the reference); false: from the dense mirror when read

    template <class V>
    void visitFields(V& v) {
      v("resolution_m", resolution_m); v("pixel_stride", pixel_stride); v("max_depth_m", max_depth_m);
      v("integrate_no_return", integrate_no_return); v("prob_hit", prob_hit); v("prob_miss", prob_miss);
      v("clamp_min", clamp_min); v("clamp_max", clamp_max); v("clamped_cells_certain", clamped_cells_certain);
      v("live_tree", live_tree);
    }
    void validate(murmur::config::Issues& issues) const;
  };

  /// Empty (all unknown) grid over the cells of bounds_W at config.resolution_m. Aborts on an
  /// invalid config or an empty box (callers validate first).
  EvaluationGrid(const Eigen::AlignedBox3d& bounds_W, const Config& config);
  ~EvaluationGrid();
  EvaluationGrid(const EvaluationGrid&) = delete;
  EvaluationGrid& operator=(const EvaluationGrid&) = delete;

  /// Integrates one frame seen from its TRUE camera pose: beams clipped to the box, hits
  /// occupied, the cells before them free. An invalid image (sensor::DepthImage::valid) is
  /// ignored (stats all zero).
  FrameIntegrationStats integrate(const sensor::DepthImage& frame);

  /// Number of cells in the box at the grid resolution (the cells whose entropy counts).
  std::size_t cellCount() const { return cell_count_; }
  /// Entropy of the all-unknown box: one bit per cell.
  double initialEntropyBits() const { return static_cast<double>(cell_count_); }
  /// Current entropy of the box (running sum), bits.
  double entropyBits() const { return entropy_bits_; }
  /// initialEntropyBits() - entropyBits().
  double entropyReductionBits() const { return initialEntropyBits() - entropy_bits_; }
  /// Entropy recomputed from scratch by walking the tree's leaves with their sizes (unknown
  /// cells = box cells - known cells); the reference for the running sum, O(leaves).
  double entropyBitsByLeafScan() const;
  /// Entropy of one cell with occupancy log_odds under this grid's counting rule, bits.
  double cellEntropyBits(float log_odds) const;
  /// Number of known (observed) cells in the box.
  std::size_t knownCellCount() const;
  /// True when the cell with this index (CellLattice order) has had an update: known, free or occupied.
  bool isKnown(std::size_t index) const { return (clamp_state_[index] & kKnownBit) != 0; }
  /// True when the cell with this index is more likely occupied than free (log-odds above 0).
  bool isOccupied(std::size_t index) const { return log_odds_[index] > 0.0F; }
  /// The cells that became known in the last integrate() call (each cell appears in exactly one
  /// call's list over the grid's life), CellLattice indices; valid until the next integrate().
  std::span<const std::uint32_t> newlyKnownCells() const;

  /// Cell-aligned region actually covered: the box rounded outwards to whole cells, frame W.
  const Eigen::AlignedBox3d& cellBounds_W() const { return cell_bounds_W_; }
  /// The box's cells as a lattice: cell indices of this grid are the lattice's indices.
  CellLattice lattice() const { return CellLattice{cell_bounds_W_.min(), config_.resolution_m, dims_}; }
  /// The underlying OcTree (read-only; cells outside the box are never created), brought up to
  /// date with the mirror first: O(cells changed since the last read) plus a prune of the tree.
  const octomap::OcTree& tree() const;
  /// The grid in OctoMap's .bt format (maximum-likelihood binary tree, for octovis).
  std::string toBinaryBt() const;
  /// The config the grid was made with.
  const Config& config() const { return config_; }

 private:
  struct Scratch;
  void collectBeam(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& end_W, bool hit,
                   FrameIntegrationStats& stats);
  octomap::OcTreeKey keyOf(std::size_t index) const;
  void markFree(std::size_t index);
  void markOccupied(std::size_t index);
  void applyUpdate(std::size_t index, bool occupied, FrameIntegrationStats& stats);
  void syncTree() const;

  Config config_;
  std::unique_ptr<octomap::OcTree> tree_;  // mutable content: synced from the mirror by tree()
  Eigen::AlignedBox3d cell_bounds_W_;
  octomap::OcTreeKey key_lo_;  // first and last cell key of the box, per axis
  octomap::OcTreeKey key_hi_;
  std::array<long, 3> dims_{};  // cells per axis
  float clamp_min_log_ = 0.0F;   // the tree's clamping thresholds, log-odds
  float clamp_max_log_ = 0.0F;
  float hit_log_ = 0.0F;   // the tree's log-odds updates of a hit and of a miss
  float miss_log_ = 0.0F;
  std::size_t cell_count_ = 0;
  double entropy_bits_ = 0.0;
  // Dense mirror of the tree's log-odds per box cell (0 = unknown), x fastest. It lets a frame skip,
  // without a tree descent, the many updates that cannot change a cell (already clamped in the
  // update's direction), and gives the entropy before an update. 5 bytes per cell.
  enum ClampState : std::uint8_t { kNotClamped = 0, kAtMin = 1, kAtMax = 2 };
  static constexpr std::uint8_t kClampBits = 3;    // clamp_state_ & kClampBits: a ClampState
  static constexpr std::uint8_t kPendingBit = 4;   // changed since the tree was last synced
  static constexpr std::uint8_t kKnownBit = 8;     // updated at least once (the tree has the cell)
  std::vector<float> log_odds_;
  mutable std::vector<std::uint8_t> clamp_state_;  // log_odds_ at a clamping threshold, checked first; kPendingBit, kKnownBit
  mutable std::vector<std::uint32_t> pending_;  // cells with kPendingBit, to write into the tree
  // Per-cell tag of the frame that last listed it (dedup within a frame without hashing). 2 bytes per cell.
  std::vector<std::uint16_t> frame_mark_;
  std::uint16_t free_tag_ = 0;  // this frame's tags: free_tag_ listed as free, free_tag_ + 1 as occupied
  std::unique_ptr<Scratch> scratch_;  // per-frame lists, kept to reuse their storage
};

/// Binary entropy of probability p, bits (0 at p = 0 or 1).
double binaryEntropyBits(double p);

}  // namespace murmur::monitor
