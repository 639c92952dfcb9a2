#pragma once

#include <cstdint>
#include <map>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "robot_agent/fulldata/global_frontiers.h"
#include "robot_agent/fulldata/global_occupancy_grid.h"

namespace murmur::fulldata {

/// The frontiers of a growing global grid, kept up to date block by block: update() rescans
/// only the blocks written since the last call (GlobalOccupancyGrid::forEachBlockVersion) and
/// their six face neighbours, whose frontier cells may have changed with them; the settled
/// test, which depends on the planner and not on the grid, is applied at query time to the
/// cached candidates. cells() and clusters() equal GlobalFrontiers' full pass over the same
/// grid. Pure; one tracker per grid.
class FrontierTracker {
 public:
  /// What one update() looked at.
  struct UpdateStats {
    std::size_t blocks = 0;            ///< allocated blocks whose version was compared
    std::size_t blocks_changed = 0;    ///< of those, written since the last update
    std::size_t blocks_rescanned = 0;  ///< changed blocks and their allocated neighbours, scanned
  };

  /// Tracks frontiers with these rules.
  explicit FrontierTracker(GlobalFrontiers rules) : rules_(std::move(rules)) {}

  /// Brings the candidates up to date with `grid` (always the same grid).
  UpdateStats update(const GlobalOccupancyGrid& grid);
  /// Frontier cells as of the last update, sorted ascending by (z, y, x): GlobalFrontiers::cells.
  std::vector<Eigen::Vector3i> cells(const GlobalFrontiers::Settled& settled = {}) const;
  /// Their clusters: GlobalFrontiers::clusters.
  std::vector<FrontierCluster> clusters(const GlobalFrontiers::Settled& settled = {}) const;
  /// The rules in use.
  const GlobalFrontiers& rules() const { return rules_; }

 private:
  static std::uint64_t keyOf(const Eigen::Vector3i& first_cell);
  static Eigen::Vector3i firstCellOf(std::uint64_t key);

  GlobalFrontiers rules_;
  std::unordered_map<std::uint64_t, std::uint64_t> versions_;  ///< per block: the version last scanned
  /// Blocks with any candidate, by packed (z, y, x) of their block coordinates: in order.
  std::map<std::uint64_t, std::vector<GlobalFrontiers::Candidate>> candidates_;
};

}  // namespace murmur::fulldata
