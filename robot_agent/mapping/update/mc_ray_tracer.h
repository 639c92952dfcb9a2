#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "robot_agent/mapping/gaussian_component.h"
#include "robot_agent/mapping/gmm/gmm_store.h"
#include "robot_agent/mapping/grid/occupancy_grid.h"

namespace murmur::mapping {

/// Monte Carlo ray tracing from the GMM into the local grid (Sec. IV-B1, Fig. 3).
/// A component's samples are a pure function of (seed, id, support): the same component
/// always casts the same beams, so refilling a slab reproduces what a fresh rebuild of the
/// box would give. Components are traced in id order. With surface_core_sigma > 0 (the
/// default), each run of components with the same origin (one frame's: ids follow frames) is
/// one batch of beams, hits first, as the frame itself was integrated
/// (OccupancyGrid::integrate): a cell holding a sample of the batch's surface cores takes no
/// misses from its other beams, so the beams of a surface seen at a grazing angle, which pass
/// through the surface's own cells before they end, do not erase it. The grouping depends on
/// the components alone, so a slab refill still reproduces a rebuild. Stateless apart from its
/// config.
class McRayTracer {
 public:
  /// Parameters, with working defaults (docs/mapping.md).
  struct Config {
    float samples_per_support = 1.0F;     ///< beams cast per point of support (1: as many as it models)
    int max_samples_per_component = 4096;  ///< cap per component
    float truncate_sigma = 3.0F;  ///< samples beyond this Mahalanobis radius are redrawn; <= store sigma_extent
    /// > 0: one frame's beams are one batch, hits first, and the samples within this many
    /// standard deviations of their component's surface (along its thinnest axis) protect their
    /// cells from the batch's misses. 0: every beam is integrated alone, in order (the paper's).
    float surface_core_sigma = 1.0F;
    /// With surface_core_sigma > 0 (hits first): a surface component's sampled beam ends where
    /// it enters the component's core (the slab
    /// of surface_core_sigma standard deviations about its mean along its thinnest axis, on the
    /// sensor's side): the part of the Gaussian behind the surface, as seen from where it was
    /// observed, frees nothing beyond the surface and marks no hit inside the solid. false (the
    /// default): every sample is a beam's end (the paper's). Off because the hits it moves onto
    /// the core's face shrink the free space (the office's safe cells 0.66x in map_safety) and a
    /// team with it covered 0.50 of the office's reachable volume in 300 s against 0.80 without.
    /// The safety layer (the robot's own evidence) guards flight instead.
    bool stop_at_surface_core = false;
    /// > 0: a surface component's samples also stay within this many standard deviations
    /// along each of its two larger axes (a box in its eigenbasis, inside the truncate_sigma
    /// ball). A planar patch of uniform extent 2a has sigma a / sqrt(3) in its plane, so at
    /// sqrt(3) (the default) the samples cover the patch and no more, where the Gaussian's
    /// tails would reach past its edges: around a corner, through the next wall, into the rock
    /// behind a curved tunnel wall. 0: only the ball (the paper's). No-return components keep
    /// the ball.
    float in_plane_truncate_sigma = 1.7320508F;

    /// Lists every field with its YAML key.
    template <class V>
    void visitFields(V& v) {
      v("samples_per_support", samples_per_support);
      v("max_samples_per_component", max_samples_per_component);
      v("truncate_sigma", truncate_sigma);
      v("surface_core_sigma", surface_core_sigma);
      v("stop_at_surface_core", stop_at_surface_core);
      v("in_plane_truncate_sigma", in_plane_truncate_sigma);
    }
    /// Reports out-of-range values.
    void validate(config::Issues& issues) const;
  };

  /// What one call did.
  struct Stats {
    std::size_t components = 0;  ///< components whose beams were sampled
    std::size_t beams = 0;       ///< sampled beams cast
    std::size_t beams_hitting = 0;  ///< of those, beams that met the target cells
  };

  /// A tracer with the default config.
  McRayTracer();
  /// Asserts a valid config.
  explicit McRayTracer(const Config& config);

  /// Fills the slabs a move exposed: each slab gets only the part of each beam inside it.
  Stats traceExposed(const GmmStore& store, const ExposedSlabs& slabs, std::uint64_t seed, OccupancyGrid& grid) const;
  /// Traces every stored component whose beams can meet `cells` into those cells only.
  /// Asserts truncate_sigma <= the store's sigma_extent (else the box query could miss beams).
  Stats traceCells(const GmmStore& store, const geometry::CellBox& cells, std::uint64_t seed, OccupancyGrid& grid) const;
  /// Traces the given components (e.g. teammates' new ones) into the whole current box.
  Stats traceComponents(std::span<const GaussianComponent> components, std::uint64_t seed, OccupancyGrid& grid) const;
  /// Traces, into the whole current box, the beams that a raise of `component`'s support from
  /// `from_support` to its current support adds: its samples past the first
  /// sampleCount(from_support). A component's samples are a prefix-stable stream, so the grid
  /// then holds the beams a fresh trace at the new support casts (with surface_core_sigma > 0:
  /// the added beams' misses skip every cell a core sample of the new count hits, and misses
  /// the earlier beams gave to cells that only the added samples hit stay).
  Stats traceSupportRaise(const GaussianComponent& component, float from_support, std::uint64_t seed,
                          OccupancyGrid& grid) const;

  /// Number of beams cast for a component of this support (>= 1 for positive support).
  int sampleCount(float support) const;
  /// Moves the ends of a surface component's beams that lie beyond its core's face on the
  /// origin's side back onto that face (Config::stop_at_surface_core).
  void stopAtCore(const GaussianComponent& c, std::span<Eigen::Vector3f> ends) const;
  /// The component's samples in W, drawn from the Gaussian truncated at truncate_sigma so that
  /// every beam stays inside the store's beam box; appended to `out` (deterministic in seed, id).
  void sample(const GaussianComponent& component, std::uint64_t seed, std::vector<Eigen::Vector3f>& out) const;

 private:
  void traceFrames(std::span<const GaussianComponent* const> components, std::uint64_t seed, const geometry::CellBox& cells,
                   OccupancyGrid& grid, Stats& stats) const;

  Config config_;
};

}  // namespace murmur::mapping
