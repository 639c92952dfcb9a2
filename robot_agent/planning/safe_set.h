#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "common/config/config_issues.h"
#include "common/motion/poly_trajectory.h"
#include "robot_agent/planning/grid_snapshot.h"

namespace murmur::planning {

/// The safe set of Sec. V: the Euclidean distance from every cell to the nearest occupied OR
/// unknown cell (exact, by the separable Felzenszwalb-Huttenlocher transform, then truncated),
/// and the collision-radius test on trajectories. Cell distances are between cell centres; a
/// point's clearance is its distance to the nearest obstacle cell's centre (the transform's
/// nearest sites), so a body at the point keeps at least clearance - half a cell diagonal from
/// anything inside an obstacle cell. Not thread-safe while update() runs; const queries are
/// thread-safe.
class SafeSet {
 public:
  struct Config {
    /// Clearance a safe point keeps to the nearest obstacle cell centre: the body's radius plus
    /// half a cell diagonal (what of an obstacle cell may lie nearer than its centre) plus a
    /// margin. 0.42 m keeps a 0.3 m body at least 0.333 m from anything the grid holds at 0.1 m.
    double collision_radius_m = 0.42;
    double truncation_m = 2.0;          ///< stored distances are clamped to this
    double free_max_probability = 0.35; ///< cells with p above this are obstacles (occupied or unknown)
    double sample_interval_s = 0.05;    ///< time between samples when checking a trajectory
    bool boundary_is_obstacle = false;  ///< also measure distance to the outside of the grid

    template <class V>
    void visitFields(V& v) {
      v("collision_radius_m", collision_radius_m);
      v("truncation_m", truncation_m);
      v("free_max_probability", free_max_probability);
      v("sample_interval_s", sample_interval_s);
      v("boundary_is_obstacle", boundary_is_obstacle);
    }
    void validate(config::Issues& issues) const;
  };

  /// An empty safe set (nothing is safe until update()).
  explicit SafeSet(Config config) : config_(config) {}

  /// The configuration in use.
  const Config& config() const { return config_; }
  /// Recomputes the distance transform of `grid` (keeps its geometry, not a reference).
  void update(const GridSnapshot& grid);

  /// Truncated distance (m) from cell `index`'s centre to the nearest obstacle cell centre.
  float distance_m(std::int64_t index) const { return distance_m_[static_cast<std::size_t>(index)]; }
  /// All truncated distances, in the grid's cell order.
  const std::vector<float>& distances_m() const { return distance_m_; }
  /// True if the cell's centre keeps at least the collision radius.
  bool isSafeCell(std::int64_t index) const { return distance_m(index) >= config_.collision_radius_m; }
  /// Per-cell 1 = safe, 0 = not (input to the fast-marching distance field).
  std::vector<std::uint8_t> safeMask() const;
  /// Clearance at a point of W: its distance to the nearest obstacle cell centre (truncated),
  /// std::nullopt outside the grid.
  std::optional<double> clearance_m(const Eigen::Vector3d& p_W) const;
  /// True if p_W is in the grid and its cell keeps the collision radius.
  bool isSafe(const Eigen::Vector3d& p_W) const { return keeps(p_W, config_.collision_radius_m); }
  /// True if every sample (every sample_interval_s, and the end) of the segment is safe.
  bool isSafe(const motion::PolySegment& segment) const { return keeps(segment, config_.collision_radius_m); }
  /// True if p_W is in the grid and keeps at least clearance_m (clearance_m(p_W) >= it; the
  /// exact look-up only near the threshold).
  bool keeps(const Eigen::Vector3d& p_W, double clearance_m) const;
  /// True if every sample of the segment (as isSafe) keeps at least clearance_m.
  bool keeps(const motion::PolySegment& segment, double clearance_m) const;
  /// True if every sample of every segment is safe; false for an empty trajectory.
  bool isSafe(const motion::PolyTrajectory& trajectory) const;

  /// Grid geometry of the last update (occupancy left empty).
  const GridSnapshot& geometry() const { return geometry_; }

 private:
  /// A cell's nearest site relative to the cell, in cells (valid = 0: none within reach).
  struct SiteOffset {
    std::int8_t dx = 0, dy = 0, dz = 0;
    std::uint8_t valid = 0;
  };
  /// Distance from p_W (in cell c) to the nearest site of c and its 26 neighbours, truncated.
  double pointClearance(const Eigen::Vector3i& c, const Eigen::Vector3d& p_W) const;

  Config config_;
  GridSnapshot geometry_;
  std::vector<float> distance_m_;
  std::vector<SiteOffset> site_offset_;
};

/// Squared exact Euclidean distance transform, in cell units, of a binary 3D grid (sites = 1),
/// x fastest. Cells farther than any site (no site at all) get +infinity. With `nearest`, also
/// the offset of one nearest site from every cell that has one, packed 10 bits per axis with a
/// bias of 512 (dx + 512 | (dy + 512) << 10 | (dz + 512) << 20); dims below 512.
std::vector<float> squaredEdt(const std::vector<std::uint8_t>& sites, const Eigen::Vector3i& dims,
                              std::vector<std::int32_t>* nearest = nullptr);

}  // namespace murmur::planning
