#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "common/config/config_issues.h"
#include "robot_agent/planning/beam_csqmi.h"
#include "robot_agent/planning/camera_model.h"
#include "robot_agent/planning/grid_snapshot.h"
#include "robot_agent/planning/view_prefix_cache.h"

namespace murmur::planning {

/// R_inf (Sec. V-A): CSQMI of camera views against a GridSnapshot, summed over the camera's
/// subsampled beams. For a sequence of views, cells crossed by an earlier view of the sequence
/// count as known at their most likely state (free below p = 0.5, else occupied) for the
/// later views, so no cell is counted twice (docs/planning.md). Holds scratch buffers: not
/// thread-safe, one per thread.
class InformationReward {
 public:
  struct Config {
    CameraModel::Config camera;  ///< the beams a view traces
    BeamCsqmi::Config csqmi;     ///< the Cauchy-Schwarz mutual information of one beam
    double min_reach_probability = 1e-4;  ///< stop a beam once P(no return so far) drops below
    double known_free_below = 0.0;        ///< p <= this counts as known free (set to the map's lower clamp)
    double known_occupied_above = 1.0;    ///< p >= this counts as known occupied (the map's upper clamp)
    /// Cells with any evidence (p != 0.5 exactly) count as known: free below this, occupied at
    /// or above. Surface cells hit and grazed in turn never settle in a log-odds grid, and would
    /// otherwise promise information forever. <= 0: off (only the two thresholds above).
    double observed_free_below = 0.0;

    template <class V>
    void visitFields(V& v) {
      v("camera", camera);
      v("csqmi", csqmi);
      v("min_reach_probability", min_reach_probability);
      v("known_free_below", known_free_below);
      v("known_occupied_above", known_occupied_above);
      v("observed_free_below", observed_free_below);
    }
    void validate(config::Issues& issues) const;
  };

  /// An evaluator with a valid Config.
  explicit InformationReward(Config config);

  /// The configuration in use.
  const Config& config() const { return config_; }
  /// The camera whose beams are traced.
  const CameraModel& camera() const { return camera_; }
  /// CSQMI (nats) of one beam from origin_W along unit dir_W, cells taken as in the grid.
  double beam(const GridSnapshot& grid, const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W);
  /// R_inf of one view (nats): sum over the subsampled beams, treated as independent.
  double view(const GridSnapshot& grid, const ViewPose& pose);
  /// Joint R_inf of views taken in order (nats); `gains`, if given, receives each view's share.
  /// With a `cache` (of this grid), prefixes already evaluated are looked up, not re-traced.
  double sequence(const GridSnapshot& grid, std::span<const ViewPose> poses, std::vector<double>* gains = nullptr,
                  ViewPrefixCache* cache = nullptr);
  /// A cell's occupancy as the reward sees it: 0 or 1 when known, else the grid's p.
  double rewardOccupancy(double p) const;
  /// Cells that carry information for the view at `pose`: uncertain (after the known rules)
  /// and reached by its beams with probability above min_reach_probability. Appended to `out`
  /// (indices into the grid, repeats possible).
  void uncertainCells(const GridSnapshot& grid, const ViewPose& pose, std::vector<std::int64_t>& out) const;

 private:
  double traceBeam(const GridSnapshot& grid, const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                   bool record);
  double viewInternal(const GridSnapshot& grid, const ViewPose& pose, bool record);

  Config config_;
  CameraModel camera_;
  BeamCsqmi csqmi_;
  std::vector<std::uint32_t> claim_epoch_;  // == epoch_: cell claimed by an earlier view
  std::uint32_t epoch_ = 0;
  bool claims_active_ = false;
  std::vector<std::int64_t> pending_;       // uncertain cells crossed by the current view
  std::vector<double> ranges_, occupancy_;
};

}  // namespace murmur::planning
