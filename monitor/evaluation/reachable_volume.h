#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stop_token>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/config/config_issues.h"
#include "monitor/evaluation/block_bits.h"
#include "monitor/evaluation/cell_lattice.h"
#include "world_sim/scene/triangle_mesh.h"

namespace murmur::monitor {

/// What computing a reachable set cost and found (telemetry; no logging in the core).
struct ReachableStats {
  std::size_t seeds_used = 0;           ///< seeds that started a flood (a free cell at or next to them)
  std::size_t seeds_rejected = 0;       ///< seeds outside the region or with no free cell next to them
  std::size_t triangle_block_pairs = 0; ///< entries of the per-block triangle lists
  std::size_t blocks_touched = 0;       ///< blocks whose free cells were classified (the flood and its fringe)
  std::size_t blocks_reachable = 0;     ///< blocks holding at least one reachable cell (kept)
  std::size_t distance_queries = 0;     ///< point-triangle distances evaluated
  std::size_t peak_bytes = 0;           ///< largest sum of the computation's own containers at one time
  std::size_t kept_bytes = 0;           ///< what the finished set keeps (block directory and bits)
};

/// The cells of a lattice a robot's body centre can reach: cells whose centre lies farther than
/// the body radius from every triangle (world_sim's CollisionChecker::isFree), inside the region,
/// joined to a seed by 6-connected paths of such cells (a flood fill). Sparse: 8 x 8 x 8-cell
/// blocks are stored only where the flood reached, behind a directory of 4 bytes per block (1/128
/// byte per cell). Immutable once computed; the const readers are thread-safe.
///
/// How it is fast: each block gets the list of triangles that can come within radius of one of
/// its cell centres (distance to the block's centre <= radius + the half diagonal of its cell
/// centres: the distance to a triangle is 1-Lipschitz). A block with an empty list is free
/// throughout; otherwise its cubes are split 8 -> 4 -> 2 -> 1 cells, dropping at each level the
/// triangles too far from the cube and settling a cube at once when no triangle is left (free)
/// or one triangle is within radius of all of it (blocked); only cubes near the radius'
/// isosurface reach single cells. The flood runs on blocks: bit dilation inside a block, face
/// bits handed to its neighbours.
class ReachableVolume {
 public:
  struct Config {
    double radius_m = 0.3;  ///< the robot body's radius: world_sim's sim.collision.radius_m

    template <class V>
    void visitFields(V& v) {
      v("radius_m", radius_m);
    }
    void validate(murmur::config::Issues& issues) const;
  };

  /// Floods the lattice's cells whose centre is inside region_W (closed box) from seeds_W. A seed
  /// starts at the cell containing it, or when that cell is not free at the free cell of its
  /// 3 x 3 x 3 neighbourhood whose centre is nearest (the first in index order on ties), and is
  /// rejected if there is none. Returns nullopt when `stop` is requested before it is done (checked
  /// between blocks). Aborts on an invalid config (callers validate first).
  static std::optional<ReachableVolume> compute(const scene::TriangleMesh& mesh_W, const CellLattice& lattice,
                                                const Eigen::AlignedBox3d& region_W, std::span<const Eigen::Vector3d> seeds_W,
                                                const Config& config, std::stop_token stop = {});

  /// True when the cell with this lattice index is reachable.
  bool contains(std::size_t cell_index) const;
  /// True when cell (i, j, k) is reachable (false outside the lattice).
  bool containsCell(long i, long j, long k) const;
  /// Number of reachable cells.
  std::size_t cellCount() const { return cell_count_; }
  /// Reachable volume, cubic metres (cells times the cell volume).
  double volume_m3() const { return static_cast<double>(cell_count_) * lattice_.cellVolume_m3(); }
  /// The lattice it was computed on.
  const CellLattice& lattice() const { return lattice_; }
  /// What the computation cost and found.
  const ReachableStats& stats() const { return stats_; }
  /// Calls f(cell_index) for every reachable cell, block by block.
  template <class F>
  void forEachCell(F&& f) const;

 private:
  ReachableVolume() = default;

  CellLattice lattice_;
  std::array<long, 3> block_dims_{};
  std::vector<std::int32_t> directory_;  // per block: index into bits_, -1 when it holds no reachable cell
  std::vector<BlockBits> bits_;          // reachable cells of the kept blocks
  std::vector<std::uint32_t> block_of_;  // the block each entry of bits_ belongs to
  std::size_t cell_count_ = 0;
  ReachableStats stats_;

  friend class ReachableFlood;
};

template <class F>
void ReachableVolume::forEachCell(F&& f) const {
  for (std::size_t n = 0; n < bits_.size(); ++n) {
    const std::size_t b = block_of_[n];
    const auto bx = static_cast<long>(b % static_cast<std::size_t>(block_dims_[0]));
    const auto by = static_cast<long>((b / static_cast<std::size_t>(block_dims_[0])) % static_cast<std::size_t>(block_dims_[1]));
    const auto bz = static_cast<long>(b / (static_cast<std::size_t>(block_dims_[0]) * static_cast<std::size_t>(block_dims_[1])));
    for (int z = 0; z < kBlockSide; ++z) {
      for (std::uint64_t w = bits_[n][static_cast<std::size_t>(z)]; w != 0; w &= w - 1) {
        const int bit = __builtin_ctzll(w);
        f(lattice_.index(bx * kBlockSide + (bit & 7), by * kBlockSide + (bit >> 3), bz * kBlockSide + z));
      }
    }
  }
}

}  // namespace murmur::monitor
