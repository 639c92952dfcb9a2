#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "robot_agent/planning/grid_snapshot.h"

namespace murmur::planning {

/// The travel distance d(x) of Sec. V-C over the traversable (safe) cells of the local grid,
/// by fast marching with the l1 closed-form update (docs/planning.md), and the distance
/// reward R_dist(x_T) = max(d(x_0) - d(x_T), 0). Not thread-safe while computing; const
/// queries are thread-safe.
class DistanceField {
 public:
  struct Config {
    double boundary_distance_scale = 1.0;  ///< boundary value = scale x Euclidean distance to the nearest outside view

    template <class V>
    void visitFields(V& v) {
      v("boundary_distance_scale", boundary_distance_scale);
    }
    void validate(config::Issues& issues) const;
  };

  /// A cell with a given initial distance (metres).
  struct Seed {
    std::int64_t index = 0;
    double distance_m = 0.0;
  };

  /// What compute() did, for telemetry.
  struct Stats {
    int interior_sources = 0;         ///< views inside the grid on a traversable cell
    int outside_views = 0;            ///< views outside the grid (they set the boundary values)
    std::int64_t boundary_seeds = 0;  ///< traversable boundary cells seeded from outside views
    std::int64_t accepted_cells = 0;  ///< cells that received a finite distance
    std::int64_t roadmap_seeds = 0;   ///< cells seeded from the roadmap's nodes (ExplorationPlanner with a TravelGraph)
    int roadmap_nodes = 0;            ///< nodes of that roadmap
  };

  /// An empty field (every distance +infinity until compute() or solve()).
  explicit DistanceField(Config config) : config_(config) {}

  /// The configuration in use.
  const Config& config() const { return config_; }
  /// Sec. V-C: views inside the grid are zero sources; traversable cells on the grid's faces
  /// start at the scaled Euclidean distance to the nearest view outside. `traversable` has
  /// one entry per cell of `geometry` (1 = safe); its occupancy is not read.
  Stats compute(const GridSnapshot& geometry, const std::vector<std::uint8_t>& traversable,
                std::span<const Eigen::Vector3d> views_W);
  /// Seeds (appended to `seeds`) for targets outside the grid: every traversable cell on the
  /// grid's faces at boundary_distance_scale x the Euclidean distance to the nearest of
  /// `outside_W` (compute()'s boundary seeding). Returns the number appended;
  /// none when `outside_W` is empty.
  std::int64_t appendBoundarySeeds(const GridSnapshot& geometry, const std::vector<std::uint8_t>& traversable,
                                   std::span<const Eigen::Vector3d> outside_W, std::vector<Seed>& seeds) const;
  /// Fast marching from arbitrary seeds (e.g. frontier cells); returns the accepted cells.
  std::int64_t solve(const GridSnapshot& geometry, const std::vector<std::uint8_t>& traversable,
                     std::span<const Seed> seeds);

  /// d at cell `index` (metres), +infinity where not reached.
  double distanceAt(std::int64_t index) const { return values_[static_cast<std::size_t>(index)]; }
  /// d at the cell containing p_W, +infinity outside the grid or where not reached.
  double distance_m(const Eigen::Vector3d& p_W) const;
  /// R_dist(x_T) = max(d(x_0) - d(x_T), 0); 0 when either is not reached.
  double reward(const Eigen::Vector3d& start_W, const Eigen::Vector3d& end_W) const;
  /// max(d0 - d(x), 0) for a start distance d0 already looked up (distance_m); 0 when either
  /// is not reached. reward(a, b) == progress(distance_m(a), b).
  double progress(double d0, const Eigen::Vector3d& p_W) const;
  /// All values, in the grid's cell order.
  const std::vector<float>& values() const { return values_; }
  /// Grid geometry of the last solve (occupancy left empty).
  const GridSnapshot& geometry() const { return geometry_; }

 private:
  Config config_;
  GridSnapshot geometry_;
  std::vector<float> values_;
  std::vector<std::uint8_t> accepted_;
};

/// Cells marked in `free_mask` that are 6-adjacent to an unknown cell (|p - 0.5| <= unknown_band):
/// the sources of the frontier-distance baseline (experiment E4). Such cells are never safe
/// (unknown is an obstacle), so the caller solves over a domain that admits them.
std::vector<std::int64_t> frontierCells(const GridSnapshot& grid, const std::vector<std::uint8_t>& free_mask,
                                        double unknown_band);

}  // namespace murmur::planning
