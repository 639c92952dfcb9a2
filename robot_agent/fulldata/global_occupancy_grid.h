#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "robot_agent/mapping/grid/beam_batch.h"
#include "common/geometry/cell_box.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"

namespace murmur::fulldata {

/// The global occupancy grid of baseline E2 (Sec. VI): every beam of the robot and of its
/// teammates, in hashed blocks of kBlockEdge^3 fixed-point log-odds cells allocated on first
/// write. Cell arithmetic (resolution, hit/miss log-odds, clamps, fixed point, the voxel walk
/// and the hits-first rule of a frame) is exactly mapping::OccupancyGrid's, so a region of this
/// grid equals a sliding grid that integrated the same beams. Not thread-safe.
class GlobalOccupancyGrid {
 public:
  /// Cells per block edge (a power of two).
  static constexpr int kBlockEdge = 16;
  /// Cells per block.
  static constexpr int kBlockCells = kBlockEdge * kBlockEdge * kBlockEdge;

  /// The region the grid may hold (frame W); beams are clipped to it.
  struct Config {
    Eigen::Vector3d bounds_min_m{-500.0, -500.0, -50.0};  ///< min corner of the mapped region
    Eigen::Vector3d bounds_max_m{500.0, 500.0, 50.0};     ///< max corner of the mapped region

    /// Lists every field with its YAML key.
    template <class V>
    void visitFields(V& v) {
      v("bounds_min_m", bounds_min_m);
      v("bounds_max_m", bounds_max_m);
    }
    /// Reports an empty or non-finite region.
    void validate(config::Issues& issues) const;
  };

  /// An empty (all unknown) grid with the cell arithmetic of `cells` (its box size is unused).
  GlobalOccupancyGrid(const mapping::OccupancyGrid::Config& cells, const Config& config);

  /// Integrates a frame as OccupancyGrid::integrate does: cells holding a return of the batch
  /// take no misses from it.
  void integrate(const mapping::BeamBatch& beams);
  /// Integrates one beam (free along it, occupied at the end if `in_range` and inside the bounds).
  bool integrateBeam(const Eigen::Vector3f& origin_W, const Eigen::Vector3f& end_W, bool in_range);

  /// Stored fixed-point log-odds of global cell `cell` (0 = unknown, also outside the bounds).
  std::int16_t rawLogOdds(const Eigen::Vector3i& cell) const;
  /// Global cell holding `p_W` (OccupancyGrid::cellOf).
  Eigen::Vector3i cellOf(const Eigen::Vector3f& p_W) const;
  /// The bounds in global cells.
  const geometry::CellBox& bounds() const { return bounds_; }
  /// The cell arithmetic in use.
  const mapping::OccupancyGrid::Config& cellConfig() const { return cells_; }
  /// Number of allocated blocks.
  std::size_t blockCount() const { return blocks_.size(); }
  /// Memory held by the blocks, bytes.
  std::size_t sizeBytes() const { return blocks_.size() * sizeof(Block); }
  /// Number of cells whose log-odds is not 0 (scans every block).
  long long observedCellCount() const;
  /// Copies the cells of `box` into `out` (x fastest, then y, then z), unknown = 0.
  void copyBox(const geometry::CellBox& box, std::vector<std::int16_t>& out) const;
  /// The cells of the block holding global cell `cell` (layout as forEachBlock), or nullptr
  /// where none is allocated (every cell unknown).
  const std::array<std::int16_t, kBlockCells>* findBlockCells(const Eigen::Vector3i& cell) const {
    const Block* b = findBlock(cell);
    return b == nullptr ? nullptr : &b->cells;
  }
  /// Calls f(first_cell, cells) for every allocated block, in no fixed order; `cells` holds
  /// the block's kBlockCells log-odds, x fastest, then y, then z, from global cell first_cell.
  template <class F>
  void forEachBlock(F&& f) const {
    for (const auto& [key, block] : blocks_) f(firstCellOfKey(key), block->cells);
  }
  /// Calls f(first_cell, version) for every allocated block, in no fixed order. A block's
  /// version changes whenever one of its cells may have been written, so a reader that kept
  /// the versions it saw knows which blocks to look at again (FrontierTracker).
  template <class F>
  void forEachBlockVersion(F&& f) const {
    for (const auto& [key, block] : blocks_) f(firstCellOfKey(key), block->version);
  }

 private:
  struct Block {
    std::array<std::int16_t, kBlockCells> cells{};
    std::array<std::uint64_t, kBlockCells / 64> hit_marks{};
    std::uint64_t version = 0;  ///< incremented by every write access (blockFor)
  };
  static std::uint64_t blockKey(const Eigen::Vector3i& block);
  static Eigen::Vector3i firstCellOfKey(std::uint64_t key);
  static Eigen::Vector3i blockOf(const Eigen::Vector3i& cell);
  static int indexInBlock(const Eigen::Vector3i& cell);
  Block* blockFor(const Eigen::Vector3i& cell);
  const Block* findBlock(const Eigen::Vector3i& cell) const;

  mapping::OccupancyGrid::Config cells_;
  geometry::CellBox bounds_;
  int hit_q_;
  int miss_q_;
  int min_q_;
  int max_q_;
  std::unordered_map<std::uint64_t, std::unique_ptr<Block>> blocks_;
  std::vector<std::pair<Block*, int>> marked_;  // integrate(): the hit marks set
};

}  // namespace murmur::fulldata
