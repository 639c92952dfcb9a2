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

/// Counts of one frame, for telemetry (ARCHITECTURE.md section 2, Telemetry).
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

/// New support of a component this frame raised.
struct SupportChange {
  ComponentId id;        ///< any owner's component
  float support = 0.0F;  ///< absolute support in this robot's store after the frame
};

/// What one frame produced: what the robot publishes in its MapDelta, and the stats.
struct FrameResult {
  /// Outcome of a frame.
  enum class Status { kOk, kBadFrame };
  Status status = Status::kOk;                  ///< kBadFrame: image rejected, nothing changed but the grid's position
  std::vector<GaussianComponent> added;         ///< new components, snapped to wire precision, ids assigned, ascending id
  std::vector<SupportChange> support_changes;   ///< ascending id
  FrameStats stats;                             ///< counts, bytes and timings
};

/// What sliding the grid did.
struct SlideResult {
  long long cells_refilled = 0;  ///< cells that entered the box (refilled from the GMM)
  McRayTracer::Stats mc;         ///< MC ray tracing of those cells
};

/// What integrating teammates' components did.
struct RemoteResult {
  std::size_t inserted = 0;   ///< new to the store
  std::size_t duplicates = 0;  ///< ids already held (re-delivery): neither inserted nor traced again
  std::size_t invalid = 0;    ///< rejected by the store (non-finite, non-SPD, negative support)
  std::size_t traced = 0;     ///< of the inserted, those whose beams meet the local box
  std::size_t mc_samples = 0;  ///< beams cast into the grid
};

/// The per-frame mapping pipeline of one robot (ARCHITECTURE.md section 3, Sec. IV): owns the
/// sliding local grid and the global GMM. Pure: no clock (time source injected), no files, no
/// DDS; randomness from the seeds passed in. Not thread-safe: one mapping thread owns it.
class FrameMapper {
 public:
  /// The sub-configs of every step (docs/mapping.md has the defaults and their reasons).
  struct Config {
    DepthToPoints::Config points;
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

  /// Empty map of robot `robot` in its `incarnation`. Asserts a valid config.
  FrameMapper(const Config& config, std::uint16_t robot, std::uint16_t incarnation, TimeSource now_s = {});

  /// Maps one depth image (seen from its pose T_W_C), the grid centred on robot_position_W.
  /// `seed` drives MC ray tracing: pass the same seed every frame so that a refilled slab equals
  /// a fresh rebuild (Fig. 3).
  FrameResult process(const sensor::DepthImage& image, const Eigen::Vector3d& robot_position_W, std::uint64_t seed);
  /// Re-centres the grid on robot_position_W and refills the exposed slabs from the GMM
  /// (process() does this first; also for moves without a frame, e.g. before integrateRemote).
  SlideResult slideTo(const Eigen::Vector3d& robot_position_W, std::uint64_t seed);
  /// Inserts teammates' components (already at wire precision) and ray traces the new ones whose
  /// beams meet the local box into the grid. Never one's own: their frames are in the grid.
  RemoteResult integrateRemote(std::span<const GaussianComponent> components, std::uint64_t seed);
  /// Sets a teammate-reported absolute support of a stored component; false if unknown.
  bool applySupport(ComponentId id, float support) { return store_.setSupport(id, support); }
  /// Sets a stored component's support to a team total that teammates raised, and ray traces
  /// the beams the raise adds into the grid when the component's beams meet the local box
  /// (McRayTracer::traceSupportRaise), so that the grid holds what teammates' supports say, as a
  /// fresh rebuild would. For raises by teammates only: one's own frames are in the grid already.
  /// False if unknown or invalid.
  bool raiseRemoteSupport(ComponentId id, float support, std::uint64_t seed);

  /// The global GMM.
  const GmmStore& store() const { return store_; }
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
  GmmStore store_;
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
