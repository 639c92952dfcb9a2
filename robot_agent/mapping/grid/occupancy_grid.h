#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "robot_agent/mapping/grid/beam_batch.h"
#include "common/geometry/cell_box.h"

namespace murmur::mapping {

/// Cells that entered the box in one move: up to three disjoint slabs (x, then y, then z).
struct ExposedSlabs {
  std::array<geometry::CellBox, 3> boxes{};  ///< the first `count` are valid, pairwise disjoint
  int count = 0;                    ///< 0 when the box did not move
};

/// Entropy reduction of one beam applied alone to the grid (Sec. IV-B2), bits; negative
/// where the beam contradicts the map (a miss on an occupied cell raises its entropy).
struct BeamEntropyChange {
  float total_bits = 0.0F;       ///< sum over the beam's cells of (H before - H after)
  float free_space_bits = 0.0F;  ///< the part from cells the beam marks free
};

/// Egocentric sliding occupancy grid (Sec. IV-B): a box of cells around the robot stored as
/// a 3D circular buffer. Global cell g is stored at (g mod size) on each axis, so moving by
/// whole cells only clears the slabs that left and never copies. Log-odds are int16 in units
/// of 1/kLogOddsScale, clamped to [min, max]. Unknown = log-odds 0 (p = 0.5). Not thread-safe.
class OccupancyGrid {
 public:
  /// Fixed-point scale of the stored log-odds (1 unit = 1/1000 of a log-odds).
  static constexpr float kLogOddsScale = 1000.0F;

  /// Parameters, with working defaults (docs/mapping.md).
  struct Config {
    float resolution_m = 0.1F;    ///< cell edge
    int size_x_cells = 160;       ///< box extent along x (16 m at 0.1 m)
    int size_y_cells = 160;       ///< box extent along y
    int size_z_cells = 64;        ///< box extent along z (6.4 m)
    float hit_log_odds = 0.85F;   ///< added at an in-range endpoint (p 0.70, OctoMap's default)
    float miss_log_odds = -0.4F;  ///< added along a beam (p 0.40, OctoMap's default)
    float min_log_odds = -2.0F;   ///< clamp (p 0.12)
    float max_log_odds = 3.5F;    ///< clamp (p 0.97)

    /// Lists every field with its YAML key.
    template <class V>
    void visitFields(V& v) {
      v("resolution_m", resolution_m);
      v("size_x_cells", size_x_cells);
      v("size_y_cells", size_y_cells);
      v("size_z_cells", size_z_cells);
      v("hit_log_odds", hit_log_odds);
      v("miss_log_odds", miss_log_odds);
      v("min_log_odds", min_log_odds);
      v("max_log_odds", max_log_odds);
    }
    /// Reports out-of-range values.
    void validate(config::Issues& issues) const;
  };

  /// An all-unknown grid centred on `center_W`. Asserts a valid config.
  OccupancyGrid(const Config& config, const Eigen::Vector3f& center_W);

  /// The config in use.
  const Config& config() const { return config_; }
  /// The current box in global cells.
  const geometry::CellBox& box() const { return box_; }
  /// Global cell holding `p_W`.
  Eigen::Vector3i cellOf(const Eigen::Vector3f& p_W) const;
  /// Centre of global cell `cell` in W.
  Eigen::Vector3f cellCenter(const Eigen::Vector3i& cell) const;
  /// Box that centres the grid on `center_W` (what moveTo would adopt).
  geometry::CellBox boxCenteredOn(const Eigen::Vector3f& center_W) const;

  /// Re-centres on `center_W` by whole cells; returns the slabs that entered (now unknown).
  ExposedSlabs moveTo(const Eigen::Vector3f& center_W);
  /// Moves the box so that its first cell is `new_min`; returns the slabs that entered.
  ExposedSlabs shiftTo(const Eigen::Vector3i& new_min);
  /// Sets every cell to unknown.
  void clear();

  /// Integrates one beam: free along it, occupied at the endpoint if `in_range` and inside.
  /// Returns false if the beam misses the box.
  bool integrateBeam(const Eigen::Vector3f& origin_W, const Eigen::Vector3f& end_W, bool in_range);
  /// As integrateBeam, but only cells inside `restrict_to` (global cells) are updated.
  bool integrateBeam(const Eigen::Vector3f& origin_W, const Eigen::Vector3f& end_W, bool in_range,
                     const geometry::CellBox& restrict_to);
  /// Integrates a frame: every beam of `beams`, except that cells holding one of the frame's
  /// returns take no misses from it (hits first, as OctoMap's insertPointCloud), so beams
  /// grazing a thin surface do not erase it.
  void integrate(const BeamBatch& beams);
  /// As integrate(beams), but only cells inside `restrict_to` (global cells) are updated, and
  /// only beams from index `walk_from` on are walked: the returns of the earlier ones still
  /// take precedence over the walked beams' misses. Returns the number of walked beams that
  /// met those cells.
  std::size_t integrate(const BeamBatch& beams, const geometry::CellBox& restrict_to, std::size_t walk_from = 0);
  /// integrate(beams), also writing into `changes` (resized to the batch) what beamEntropyChange
  /// gives for each beam against the grid before the frame, in one walk per beam instead of
  /// two: bit-identical to beamEntropyChange on every beam first, then integrate.
  void integrateWithChanges(const BeamBatch& beams, std::vector<BeamEntropyChange>& changes);
  /// Entropy reduction the beam alone would cause, against the current contents (no update).
  BeamEntropyChange beamEntropyChange(const Eigen::Vector3f& origin_W, const Eigen::Vector3f& end_W,
                                      bool in_range) const;

  /// Stored fixed-point log-odds of global cell `cell` (0 = unknown, also outside the box).
  std::int16_t rawLogOdds(const Eigen::Vector3i& cell) const;
  /// Log-odds of global cell `cell`.
  float logOdds(const Eigen::Vector3i& cell) const { return static_cast<float>(rawLogOdds(cell)) / kLogOddsScale; }
  /// Occupancy probability of `cell` (0.5 unknown or outside).
  float probability(const Eigen::Vector3i& cell) const;
  /// Binary entropy of `cell`, bits (1 when unknown).
  float entropyBits(const Eigen::Vector3i& cell) const;
  /// Sum of the binary entropies of all cells in the box, bits.
  double totalEntropyBits() const;
  /// Number of cells whose log-odds is not 0.
  long long observedCellCount() const;
  /// Memory held by the cells, bytes.
  std::size_t sizeBytes() const { return cells_.size() * sizeof(std::int16_t); }

  /// Binary entropy, bits, of fixed-point log-odds `q` (any value in [min, max]).
  float entropyOfRaw(int q) const { return entropy_bits_[static_cast<std::size_t>(q - min_q_)]; }

 private:
  std::size_t storageIndex(const Eigen::Vector3i& cell) const;
  void clearBox(const geometry::CellBox& cells);
  bool integrateClipped(const Eigen::Vector3f& origin_W, const Eigen::Vector3f& end_W, bool in_range,
                        const geometry::CellBox& clip);

  Config config_;
  Eigen::Vector3i size_;
  geometry::CellBox box_;
  int hit_q_;
  int miss_q_;
  int min_q_;
  int max_q_;
  std::vector<std::int16_t> cells_;  // x fastest, then y, then z; storage index of g = g mod size_
  std::vector<float> entropy_bits_;  // binary entropy per fixed-point log-odds in [min_q_, max_q_]
  void markHits(const BeamBatch& beams);
  void clearMarks();

  std::vector<std::uint8_t> hit_marks_;  // integrate(): kHitMark on cells holding a return of the frame, kTouchedMark
  std::vector<std::size_t> marked_;      // integrate(): the cells set in hit_marks_
  std::vector<std::int16_t> before_;     // integrateWithChanges(): a touched cell's value before the frame
};

}  // namespace murmur::mapping
