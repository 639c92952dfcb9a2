#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/config/config_issues.h"
#include "common/motion/poly_trajectory.h"
#include "common/sensor/depth_image.h"

namespace murmur::planning {

/// What the robot itself has recently seen, kept apart from the shared map: the cells its own
/// depth frames crossed (free) or ended in (hit) within the last window_s, near the robot. The
/// shared map proposes motion; this evidence disposes (ExplorationProblem's first action): a
/// body never comes near a cell the robot's own camera saw occupied, and flies only through
/// cells its camera (or its body) found free. A hit outweighs any number of misses within the
/// window (a grazing beam of the same or a later frame does not erase a surface). Cells live in
/// a circular buffer of size_xy x size_xy x size_z cells, tagged with their world index, so the
/// buffer follows the robot without copying. Pure; not thread-safe while integrating.
class OwnEvidence {
 public:
  struct Config {
    double resolution_m = 0.1;  ///< cell edge (the mapping grid's)
    int size_xy_cells = 96;     ///< buffer extent along x and y (9.6 m at 0.1 m)
    int size_z_cells = 80;      ///< buffer extent along z
    double max_range_m = 4.0;   ///< beams are integrated this far (the next seconds of flight)
    int pixel_stride = 2;       ///< every n-th pixel in u and v (2: 3.9 cm apart at 2 m for a 160-pixel, 90 degree camera)
    double window_s = 20.0;     ///< evidence older than this is forgotten (simulated seconds)

    template <class V>
    void visitFields(V& v) {
      v("resolution_m", resolution_m);
      v("size_xy_cells", size_xy_cells);
      v("size_z_cells", size_z_cells);
      v("max_range_m", max_range_m);
      v("pixel_stride", pixel_stride);
      v("window_s", window_s);
    }
    void validate(config::Issues& issues) const;
  };

  explicit OwnEvidence(Config config);

  const Config& config() const { return config_; }
  /// Integrates one own depth frame taken at now_s (a no-return pixel frees its beam up to the
  /// camera's max_range_m on z). An invalid image (sensor::DepthImage::valid) changes nothing.
  void integrate(const sensor::DepthImage& frame, double now_s);
  /// Marks the cells whose centre lies within radius_m of centre_W as seen free at now_s
  /// (space the body itself occupied: the launch site, the trail).
  void markFree(const Eigen::Vector3d& centre_W, double radius_m, double now_s);
  /// True if a cell the robot saw occupied within the window has its centre within radius_m
  /// of p_W.
  bool occupiedNear(const Eigen::Vector3d& p_W, double radius_m, double now_s) const;
  /// The distance from p_W to the nearest centre of a cell the robot saw occupied within the
  /// window, if one lies within radius_m; radius_m otherwise.
  double hitClearance(const Eigen::Vector3d& p_W, double radius_m, double now_s) const;
  /// True if p_W's cell was seen free within the window and not occupied since.
  bool seenFree(const Eigen::Vector3d& p_W, double now_s) const;
  /// True if p_W's own cell and every cell whose centre lies within radius_m of p_W and within
  /// half_height_m of it vertically (the slice of a body sphere at its own height) was seen free
  /// within the window and not occupied since: a body of that radius at p_W lies in space the
  /// robot observed free, at its own height. The slice lies inside the sphere, so the body's
  /// own volume (markFree with the same radius, every frame) keeps the place it hovers at
  /// confirmed however long it stays.
  bool seenFreeAround(const Eigen::Vector3d& p_W, double radius_m, double half_height_m, double now_s) const;

 private:
  struct Slot {
    std::int64_t key = -1;  ///< packed world cell, -1: empty
    float hit_s = -1e30F;   ///< last own hit
    float free_s = -1e30F;  ///< last own pass (or body)
  };
  static std::int64_t pack(const Eigen::Vector3i& cell);
  Eigen::Vector3i cellOf(const Eigen::Vector3d& p_W) const;
  std::size_t slotOf(const Eigen::Vector3i& cell) const;
  Slot& touch(const Eigen::Vector3i& cell);
  const Slot* find(const Eigen::Vector3i& cell) const;
  /// Seen free within the window and not occupied since (`s` may be null: never seen).
  bool freeAt(const Slot* s, double now_s) const;
  Eigen::Vector3d cellCentre(const Eigen::Vector3i& cell) const;
  /// True if `pred(slot, offset)` holds for the slot (null when never seen) of some cell whose
  /// centre lies within half_extent of p_W on every axis (offset: centre - p_W); stops at the
  /// first.
  template <class Pred>
  bool anyCellInBox(const Eigen::Vector3d& p_W, const Eigen::Vector3d& half_extent, Pred&& pred) const {
    const Eigen::Vector3i lo = cellOf(p_W - half_extent);
    const Eigen::Vector3i hi = cellOf(p_W + half_extent);
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x)
          if (pred(find({x, y, z}), Eigen::Vector3d(cellCentre({x, y, z}) - p_W))) return true;
    return false;
  }
  /// Walks the cells from origin_W along unit dir_W for length_m (geometry::traverseSegment over
  /// the circular buffer); marks them free and, with `hit`, the last one occupied.
  void traceBeam(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W, double length_m, bool hit, float now_s);

  Config config_;
  std::vector<Slot> slots_;
};

/// How a motion is confirmed against the robot's own evidence (confirms()).
struct EvidenceRule {
  /// No own hit's cell centre within this of any sample: the safe set's collision radius, so
  /// whatever the camera saw keeps a 0.3 m body 0.333 m off, as the map's obstacles do (a map
  /// that agrees with the camera never trips it).
  double veto_radius_m = 0.42;
  bool require_seen_free = true;  ///< every sample's cell was seen free by the robot (or its body)
  /// With require_seen_free, every cell whose centre lies within this of a sample (and within
  /// seen_free_half_height_m of it vertically) was seen free: the body's width, not only
  /// its centre, moves through observed space (a door jamb beside the robot, outside the
  /// camera's field of view, is not assumed away). 0: the sample's own cell only.
  double seen_free_radius_m = 0.3;
  /// The vertical half extent of that disc. A forward camera never sees the cells just above
  /// and below its own body (at 0.3 m below and 0.2 m ahead they lie 56 degrees under its axis,
  /// outside a +-37 degree field of view): a robot that stopped and turned could then never
  /// move off in its new heading. Floors and ceilings are seen from afar and vetoed as hits
  /// (veto_radius_m) and kept off by the map's collision radius.
  double seen_free_half_height_m = 0.1;
  double sample_interval_s = 0.05;  ///< time between samples along the segment
  double brake_step_m = 0.1;        ///< spacing of the samples along each stopping path

  template <class V>
  void visitFields(V& v) {
    v("veto_radius_m", veto_radius_m);
    v("require_seen_free", require_seen_free);
    v("seen_free_radius_m", seen_free_radius_m);
    v("seen_free_half_height_m", seen_free_half_height_m);
    v("sample_interval_s", sample_interval_s);
    v("brake_step_m", brake_step_m);
  }
  void validate(config::Issues& issues) const;
};

/// True if every sample of `segment`, and of the stop from its end that the robot flies when no
/// plan comes then (brakeToRest at brake_mps2), keeps the rule against `evidence` at now_s: a
/// robot that flies it and finds no plan at its end stops inside space it has itself observed free.
bool confirms(const OwnEvidence& evidence, const motion::PolySegment& segment, const EvidenceRule& rule, double now_s,
              double brake_mps2);

/// True if `segment`, a flight from rest that ends at rest (a retreat), keeps `evidence` at
/// now_s: every sample's body disc lies in space the robot saw free (with require_seen_free), and no
/// sample comes closer to an own hit than veto_radius_m or than the segment's start already is.
/// A robot that stopped near a surface seen after its stop was confirmed may still move away
/// from it, never towards it.
bool confirmsWayBack(const OwnEvidence& evidence, const motion::PolySegment& segment, const EvidenceRule& rule,
                     double now_s);

}  // namespace murmur::planning
