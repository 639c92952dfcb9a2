#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>

#include <Eigen/Geometry>

#include "common/config/config_issues.h"
#include "robot_agent/fulldata/global_occupancy_grid.h"
#include "robot_agent/fulldata/local_grid_cut.h"
#include "robot_agent/fulldata/point_batch.h"
#include "robot_agent/fulldata/point_outbox.h"
#include "common/sensor/depth_image.h"
#include "robot_agent/mapping/frame/depth_to_points.h"
#include "robot_agent/mapping/frame/point_cloud.h"
#include "robot_agent/mapping/update/novelty_filter.h"

namespace murmur::fulldata {

/// What one own frame did.
struct FullDataFrameStats {
  bool ok = true;                 ///< false: bad image, nothing integrated
  std::size_t points_in = 0;      ///< points of the image (returns and no-return beams)
  std::size_t novel_hits = 0;     ///< novel returns queued for the team
  std::size_t novel_misses = 0;   ///< novel no-return beams queued for the team
  std::size_t batches = 0;        ///< point batches queued
  CutMoveStats cut;               ///< the local cut's move
};

/// Cumulative counters, for telemetry and the run's fulldata report.
struct FullDataTotals {
  std::uint64_t frames = 0;
  std::uint64_t bad_frames = 0;
  std::uint64_t points_in = 0;
  std::uint64_t points_novel = 0;        ///< own novel points shared
  std::uint64_t batches_queued = 0;
  std::uint64_t novel_points_bytes = 0;  ///< payload of the queued batches
  std::uint64_t raw_depth_bytes = 0;     ///< counterfactual: the raw uint16 images
  std::uint64_t remote_batches = 0;      ///< teammates' batches integrated
  std::uint64_t remote_points = 0;       ///< teammates' points integrated
  std::uint64_t rejected = 0;            ///< teammates' batches refused
  std::uint64_t unreachable_cells = 0;   ///< cut refills that could not reproduce a value (0 expected)
};

/// Rejects per reason (index: PointReject).
using PointRejectCounts = std::array<std::uint64_t, static_cast<std::size_t>(PointReject::kCount)>;

/// Baseline E2's mapping for one robot (Sec. VI): its own frames and the team's novel points
/// go into a global occupancy grid; the planner's local grid is cut from it around the robot;
/// the robot's novel points (novelty of Sec. IV-B2 against that local grid, i.e. against what
/// the team already shared) are queued as point batches. Pure: no DDS, no clock.
class FullDataMapper {
 public:
  /// The `experiment.full_data` section.
  struct Config {
    GlobalOccupancyGrid::Config global;  ///< region of the global grid
    PointOutbox::Config outbox;          ///< release of the batches
    int max_points_per_batch = 4096;     ///< a frame's novel points are split into batches of at most this
    bool share_misses = true;            ///< share novel no-return beams too (free space)
    int max_points_received = 65536;     ///< larger received batches are refused
    double max_beam_length_m = 50.0;     ///< received points farther from their origin are refused

    /// Lists every field with its YAML key.
    template <class V>
    void visitFields(V& v) {
      v("global", global);
      v("outbox", outbox);
      v("max_points_per_batch", max_points_per_batch);
      v("share_misses", share_misses);
      v("max_points_received", max_points_received);
      v("max_beam_length_m", max_beam_length_m);
    }
    /// Reports out-of-range values.
    void validate(config::Issues& issues) const;
  };

  /// An empty map of robot `robot` in a team of `team_size`, with the mapping pipeline's
  /// point conversion, grid arithmetic (and local box) and novelty threshold.
  FullDataMapper(const Config& config, const mapping::DepthToPoints::Config& points,
                 const mapping::OccupancyGrid::Config& grid, const mapping::NoveltyFilter::Config& novelty,
                 std::uint16_t robot, std::uint16_t incarnation, int team_size, double link_bytes_per_s);

  /// Integrates one own depth image (seen from its pose T_W_C), the cut centred on the robot;
  /// queues its novel points.
  FullDataFrameStats onFrame(const sensor::DepthImage& image, const Eigen::Vector3d& robot_position_W,
                             std::uint64_t stamp_ns);
  /// Validates and integrates a teammate's batch; the reason if refused.
  std::optional<PointReject> onRemote(const PointBatch& batch);
  /// Checks a received batch against the bounds (no change).
  std::optional<PointReject> check(const PointBatch& batch) const;
  /// The next batch to publish at wall time `now_s`, or nothing.
  std::optional<PointBatch> nextOutgoing(double now_s) { return outbox_.next(now_s); }

  /// The local grid (what the planner reads).
  const mapping::OccupancyGrid& localGrid() const { return cut_.grid(); }
  /// The global grid.
  const GlobalOccupancyGrid& globalGrid() const { return global_; }
  /// Cumulative counters.
  const FullDataTotals& totals() const { return totals_; }
  /// Points integrated per teammate.
  const std::map<std::uint16_t, std::uint64_t>& remotePointsBySender() const { return by_sender_; }
  /// Rejects per reason.
  const PointRejectCounts& rejects() const { return rejects_; }
  /// The outbox.
  const PointOutbox& outbox() const { return outbox_; }

 private:
  void queueNovel(const std::vector<std::uint32_t>& novel, std::uint64_t stamp_ns);

  Config config_;
  std::uint16_t robot_;
  std::uint16_t incarnation_;
  int team_size_;
  mapping::DepthToPoints to_points_;
  mapping::NoveltyFilter novelty_;
  GlobalOccupancyGrid global_;
  LocalGridCut cut_;
  PointOutbox outbox_;
  mapping::PointCloud cloud_;
  BatchBeams remote_beams_;
  std::uint32_t seq_ = 0;
  FullDataTotals totals_;
  std::map<std::uint16_t, std::uint64_t> by_sender_;
  PointRejectCounts rejects_{};
};

}  // namespace murmur::fulldata
