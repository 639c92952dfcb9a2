#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "common/config/config_issues.h"
#include "common/sensor/depth_image.h"
#include "robot_agent/mapping/em/gmm_fitter.h"
#include "robot_agent/mapping/frame/depth_to_points.h"
#include "robot_agent/mapping/frame/point_cloud.h"
#include "robot_agent/mapping/gaussian_component.h"
#include "robot_agent/mapping/gmm/gmm_store.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"
#include "robot_agent/mapping/pipeline/component_id_allocator.h"
#include "robot_agent/mapping/update/component_updater.h"
#include "robot_agent/mapping/update/mc_ray_tracer.h"
#include "robot_agent/mapping/update/novelty_filter.h"

namespace murmur::mapping {

/// Seconds spent in each step of one frame, from the injected time source (0 without one).
struct FrameTimings {
  double points_s = 0.0;     ///< depth image -> points
  double slide_s = 0.0;      ///< grid move and MC ray tracing of the exposed slabs (Sec. IV-B1)
  double novelty_s = 0.0;    ///< point novelty (Sec. IV-B2); with one_walk only the threshold on the measured changes
  double integrate_s = 0.0;  ///< whole frame into the grid; with one_walk also measuring each beam's novelty
  double update_s = 0.0;     ///< component updates (Sec. IV-B3)
  double em_s = 0.0;         ///< EM on the unmatched novel points (Sec. IV-A)
  double insert_s = 0.0;     ///< snapping, ids, store inserts
  double total_s = 0.0;      ///< the whole process() call
};

/// Counts of one frame, for telemetry (docs/monitor.md).
struct FrameStats {
  std::size_t points_in = 0;               ///< points from the image (returns and no-return beams)
  std::size_t points_in_range = 0;         ///< of those, returns
  std::size_t novel = 0;                   ///< points above the novelty threshold
  std::size_t matched = 0;                 ///< novel points absorbed by existing components
  std::size_t em_points = 0;               ///< novel points left for EM
  std::size_t new_components = 0;          ///< components inserted into the store
  std::size_t dropped_unrepresentable = 0;  ///< EM components the wire precision cannot carry
  std::size_t support_updates = 0;         ///< components whose support rose
  long long slab_cells_refilled = 0;       ///< cells exposed by the move and refilled from the GMM
  std::size_t mc_components = 0;           ///< components sampled for the exposed slabs
  std::size_t mc_samples = 0;              ///< MC beams cast into the exposed slabs
  int em_iterations = 0;                   ///< in-range plus no-return EM iterations
  std::size_t store_components = 0;        ///< components in the global GMM after the frame
  std::size_t map_file_bytes = 0;          ///< the map's size in gmm_codec's binary format (61 B per component + header)
  std::size_t map_wire_bytes = 0;          ///< the map's size on the wire (wire::kComponentBytes per component)
  std::size_t novel_points_bytes = 0;      ///< counterfactual: wire::kPointBytes per novel point + a sensor origin
  std::size_t raw_depth_bytes = 0;         ///< counterfactual: the raw uint16 depth image
  std::size_t delta_bytes = 0;             ///< MapDelta payload estimate: components and support updates at their wire sizes
  FrameTimings timings;                    ///< per-step durations
};

/// What one frame produced: the robot's own evidence for its map's owner to apply (new
/// components, support increments of stored ones), and the stats.
struct FrameResult {
  /// Outcome of a frame.
  enum class Status { kOk, kBadFrame };
  Status status = Status::kOk;                    ///< kBadFrame: image rejected, nothing produced but the grid's move
  std::vector<GaussianComponent> added;           ///< new components, snapped to wire precision, ids assigned, ascending id
  std::vector<SupportIncrement> support_increments;  ///< support the frame adds to stored components, ascending id
  FrameStats stats;                               ///< counts, bytes and timings
};

/// What sliding the grid did.
struct SlideResult {
  long long cells_refilled = 0;  ///< cells that entered the box (refilled from the GMM)
  McRayTracer::Stats mc;         ///< MC ray tracing of those cells
};

/// What ray tracing components new to the store did.
struct TraceResult {
  std::size_t traced = 0;      ///< components whose beams meet the local box
  std::size_t mc_samples = 0;  ///< beams cast into the grid
};

/// The per-frame mapping pipeline of one robot (docs/mapping.md, "Per-frame order"; Sec. IV): owns the
/// sliding local grid; reads the global GMM (owned by the caller: sharing::TeamMap on a robot,
/// SoloMap alone) and emits what a frame adds to it. Pure: no clock (time source injected), no
/// files, no DDS; randomness from the seeds passed in. Not thread-safe: one mapping thread owns it.
class FrameMapper {
 public:
  /// The sub-configs of every step (docs/mapping.md has the defaults and their reasons).
  struct Config {
    DepthToPoints::Config points;  ///< which pixels become points, and the no-return beams
    OccupancyGrid::Config grid;
    GmmStore::Config store;
    McRayTracer::Config mc;
    NoveltyFilter::Config novelty;
    ComponentUpdater::Config updater;
    GmmFitter::Config em;
    bool one_walk = true;  ///< novelty and integration in one walk per beam (false: two walks, the bit-identical reference)

    /// Lists every field with its YAML key.
    template <class V>
    void visitFields(V& v) {
      v("points", points);
      v("grid", grid);
      v("store", store);
      v("mc", mc);
      v("novelty", novelty);
      v("updater", updater);
      v("em", em);
      v("one_walk", one_walk);
    }
    /// Reports bad values of every sub-config and the cross-checks between them.
    void validate(config::Issues& issues) const;
  };

  /// Seconds from an arbitrary epoch; the robot process passes a steady clock.
  using TimeSource = std::function<double()>;

  /// The pipeline of robot `robot` in its `incarnation`, empty grid. Asserts a valid config.
  FrameMapper(const Config& config, std::uint16_t robot, std::uint16_t incarnation, TimeSource now_s = {});

  /// Maps one depth image (seen from its pose T_W_C) against `store`, the grid centred on
  /// robot_position_W: the frame goes into the grid; its new components and support increments
  /// come back for the store's owner to apply (`store` is read only, as it was before the frame).
  /// `seed` drives MC ray tracing: pass the same seed every frame so that a refilled slab equals
  /// a fresh rebuild (Fig. 3).
  FrameResult process(const sensor::DepthImage& image, const Eigen::Vector3d& robot_position_W, std::uint64_t seed,
                      const GmmStore& store);
  /// Re-centres the grid on robot_position_W and refills the exposed slabs from `store`
  /// (process() does this first; also for moves without a frame, e.g. before tracing remote data).
  SlideResult slideTo(const Eigen::Vector3d& robot_position_W, std::uint64_t seed, const GmmStore& store);
  /// Ray traces components just inserted into the store (teammates' or a checkpoint's, as
  /// inserted) into the grid, those whose beams meet the local box, in id order as a fresh
  /// rebuild would. Never one's own frames' components: their frames are in the grid.
  TraceResult traceNew(std::span<const GaussianComponent> components, std::uint64_t seed);
  /// Ray traces the beams a teammates' raise of `component`'s support (from `from` to its
  /// support now) adds, when its beams meet the local box (McRayTracer::traceSupportRaise), so
  /// that the grid holds what teammates' supports say. For raises by teammates only.
  void traceRaise(const GaussianComponent& component, float from, std::uint64_t seed);

  /// The sliding local grid.
  const OccupancyGrid& grid() const { return grid_; }
  /// Points of the last processed frame (frame W).
  const PointCloud& lastCloud() const { return cloud_; }
  /// The config in use.
  const Config& config() const { return config_; }
  /// Counter of the next own component id.
  std::uint32_t nextCounter() const { return ids_.nextCounter(); }

 private:
  double now() const { return now_s_ ? now_s_() : 0.0; }
  void gatherUnmatched(std::span<const std::uint32_t> unmatched);

  Config config_;
  TimeSource now_s_;
  ComponentIdAllocator ids_;
  DepthToPoints to_points_;
  OccupancyGrid grid_;
  McRayTracer tracer_;
  NoveltyFilter novelty_;
  ComponentUpdater updater_;
  GmmFitter fitter_;
  PointCloud cloud_;                       // the frame's points
  PointCloud unmatched_;                   // novel points left for EM
  std::vector<GaussianComponent> fitted_;  // EM output before snapping
  std::vector<BeamEntropyChange> changes_;  // per beam of the frame: its novelty measure
};

}  // namespace murmur::mapping
