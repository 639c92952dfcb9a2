#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "robot_agent/fulldata/global_occupancy_grid.h"
#include "common/geometry/cell_box.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"

namespace murmur::fulldata {

/// Frontier cells of one cube of the clustering: their centroid and number.
struct FrontierCluster {
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();  ///< mean of the cells' centres, frame W
  int cells = 0;                                         ///< frontier cells in the cube
};

/// Frontiers of the global occupancy grid (baseline E4 over the team's map, Sec. VI): free
/// cells with an unknown 6-neighbour, with the planner's tests (planning::frontierCells over a
/// fenced local snapshot: free at p <= free_max_probability, unknown at |p - 0.5| <=
/// unknown_band, neighbours outside the region are fenced, i.e. not unknown). Only cells whose
/// centres lie in the region count. Pure.
class GlobalFrontiers {
 public:
  /// The `experiment.full_data.frontiers` section.
  struct Config {
    Eigen::Vector3d region_min_m{-500.0, -500.0, -50.0};  ///< min corner of the region (the geofence), frame W
    Eigen::Vector3d region_max_m{500.0, 500.0, 50.0};     ///< max corner of the region, frame W
    double free_max_probability = 0.35;                   ///< free at or below (planning.safe_set's)
    double unknown_band = 0.01;                           ///< unknown within 0.5 +- this (the planner's)
    double cluster_edge_m = 1.0;                          ///< edge of the clustering cubes

    /// Lists every field with its YAML key.
    template <class V>
    void visitFields(V& v) {
      v("region_min_m", region_min_m);
      v("region_max_m", region_max_m);
      v("free_max_probability", free_max_probability);
      v("unknown_band", unknown_band);
      v("cluster_edge_m", cluster_edge_m);
    }
    /// Reports an empty region, thresholds outside (0, 0.5) and a non-positive cube edge.
    void validate(config::Issues& issues) const;
  };

  /// Frontier extraction with the cell arithmetic of `cells` (resolution, clamps).
  GlobalFrontiers(const mapping::OccupancyGrid::Config& cells, const Config& config);

  /// Unknown cells the robot has given up on (the planner's settled cells, global cells): they
  /// count as known, so a free cell whose only unknown neighbours are settled is no frontier.
  using Settled = std::function<bool(const Eigen::Vector3i&)>;

  /// A free region cell with unknown face neighbours inside the region, before the settled
  /// test: bit k of unknown_faces is set when neighbour kFaces[k] is unknown.
  struct Candidate {
    Eigen::Vector3i cell;
    std::uint8_t unknown_faces = 0;
  };
  /// The six face offsets, in the order of Candidate::unknown_faces' bits.
  static const std::array<Eigen::Vector3i, 6> kFaces;

  /// Frontier cells in global cells, sorted ascending by (z, y, x).
  std::vector<Eigen::Vector3i> cells(const GlobalOccupancyGrid& grid, const Settled& settled = {}) const;
  /// The frontier cells binned in cubes of cluster_edge_m (aligned at the world origin),
  /// sorted by cube (z, y, x).
  std::vector<FrontierCluster> clusters(const GlobalOccupancyGrid& grid, const Settled& settled = {}) const;
  /// The candidates of the block whose first cell is `first` (none if it is not allocated),
  /// appended to `out` in the block's cell order. A candidate's status depends on its block
  /// and the six blocks beside it only.
  void blockCandidates(const GlobalOccupancyGrid& grid, const Eigen::Vector3i& first, std::vector<Candidate>& out) const;
  /// True if the candidate has an unknown neighbour that is not settled: a frontier cell.
  static bool isFrontier(const Candidate& candidate, const Settled& settled);
  /// Bins frontier cells into clusters (cubes of cluster_edge_m); cells added in the same
  /// order give bit-identical centroids.
  class Bins {
   public:
    /// Bins in cubes of `cube_m` over cells of `resolution_m`.
    Bins(double resolution_m, double cube_m) : res_(resolution_m), cube_(cube_m) {}
    /// Adds one frontier cell.
    void add(const Eigen::Vector3i& cell);
    /// The clusters, sorted by cube (z, y, x).
    std::vector<FrontierCluster> clusters() const;

   private:
    struct Bin {
      Eigen::Vector3i cube;
      Eigen::Vector3d sum;
      int cells;
    };
    double res_;
    double cube_;
    std::unordered_map<std::uint64_t, std::size_t> index_;  ///< packed cube -> bins_
    std::vector<Bin> bins_;
  };
  /// Empty bins with this extraction's cube edge.
  Bins bins() const { return Bins(static_cast<double>(cells_.resolution_m), config_.cluster_edge_m); }
  /// The allocated blocks' first cells sorted by (z, y, x): the order clusters() bins in.
  static std::vector<Eigen::Vector3i> blocksInOrder(const GlobalOccupancyGrid& grid);
  /// The region in global cells (cells whose centres lie in [region_min_m, region_max_m]).
  const geometry::CellBox& region() const { return region_; }

 private:
  bool isFree(int q) const;
  bool isUnknown(int q) const;

  mapping::OccupancyGrid::Config cells_;
  Config config_;
  geometry::CellBox region_;
  int min_q_;
  std::vector<std::uint8_t> free_;     // per q - min_q_
  std::vector<std::uint8_t> unknown_;  // per q - min_q_
};

}  // namespace murmur::fulldata
