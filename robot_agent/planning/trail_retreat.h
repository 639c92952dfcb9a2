#pragma once

#include <deque>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "common/motion/poly_trajectory.h"
#include "robot_agent/planning/grid_snapshot.h"

namespace murmur::planning {

/// Straight rest-to-rest flight from `from_W` to `to_W` in `duration_s` (quintic blend, zero
/// velocity and acceleration at both ends, yaw held), starting at start_s. Peak speed
/// 1.875 d / T, peak acceleration 5.774 d / T^2 for a distance d.
motion::PolyTrajectory restToRest(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W, double yaw_rad,
                                  double start_s, double duration_s);

/// A stop from `state` (moving, time start_s): position, velocity and acceleration per axis by a
/// quintic to rest at state.position + velocity T / 2, yaw rate to zero likewise, in
/// T = max(min_duration_s, 1.5 |velocity| / max_acceleration_mps2). From zero acceleration the
/// speed falls as a smoothstep, peak deceleration 1.5 |velocity| / T.
motion::PolyTrajectory brakeToRest(const motion::FlatState& state, double start_s, double max_acceleration_mps2,
                                   double min_duration_s = 0.3);

/// A second opinion on a straight rest-to-rest chord from `from_W` to `to_W` (the robot's own
/// evidence, SearchWorker::confirmsChord): true if the body may fly it. Empty: no second opinion.
using ChordConfirmed = std::function<bool(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W)>;

/// Where to back off to when nothing ahead is safe (docs/planning.md, "Retreat"): the newest
/// point of the robot's own trail (oldest first) at least `distance_m` from `position_W` and
/// from every point of `avoid_W` (where earlier retreats started: never back to where it was
/// stuck) whose straight chord from there crosses only cells of `grid` at or below
/// free_max_probability (sampled every half cell; the trail itself is carved free) and which
/// `confirmed` accepts: the shared map's centre line alone says nothing of a body flown
/// sideways past a corner it never faced. nullopt if there is none.
std::optional<Eigen::Vector3d> trailRetreatTarget(const std::deque<Eigen::Vector3d>& trail_W,
                                                  const Eigen::Vector3d& position_W, const GridSnapshot& grid,
                                                  double distance_m, float free_max_probability,
                                                  const std::vector<Eigen::Vector3d>& avoid_W = {},
                                                  const ChordConfirmed& confirmed = {});

/// True if every point of the straight chord from `from_W` to `to_W` (sampled every
/// tolerance_m) lies within tolerance_m of the polyline of `trail_W` (oldest first): a retreat
/// that retraces the way the body itself just flew, through the volume it swept.
bool chordFollowsTrail(const std::deque<Eigen::Vector3d>& trail_W, const Eigen::Vector3d& from_W,
                       const Eigen::Vector3d& to_W, double tolerance_m);

/// The way back along the robot's own trail (oldest first) from its newest point, for at most
/// length_m of flight (docs/planning.md, "Retrace"): the trail as a graph whose edges join
/// consecutive points (flown) and points within hop_m of each other (the same place passed
/// twice, so a way back may leave an earlier retrace where it crossed older trail), searched
/// for the oldest point within length_m of path. Returned as the points to fly through, the
/// newest point first, thinned so that each straight chord between consecutive ones retraces
/// the trail within tolerance_m (chordFollowsTrail): the volume the body itself swept. Empty if
/// no point is reached past tolerance_m.
std::vector<Eigen::Vector3d> trailRetracePath(const std::deque<Eigen::Vector3d>& trail_W, double length_m, double hop_m,
                                              double tolerance_m);

/// Rest-to-rest straight flights through `waypoints_W` (from its first point; restToRest each),
/// each lasting 1.875 d / peak_speed_mps (its peak speed) or min_segment_s if longer, yaw held.
motion::PolyTrajectory restToRestPath(const std::vector<Eigen::Vector3d>& waypoints_W, double yaw_rad, double start_s,
                                      double peak_speed_mps, double min_segment_s);

/// Where to back off to from a contact (docs/planning.md, "Bumper"): the point distance_m
/// straight back from `stop_W` against the unit `direction_W` the body was stopped going in, or,
/// if that chord crosses a cell of `grid` above free_max_probability, the point 3/4 or 1/2 of
/// the way. Straight back moves away from every point that could have stopped the body. nullopt
/// if none of the three chords is free.
std::optional<Eigen::Vector3d> contactBackOffTarget(const Eigen::Vector3d& stop_W, const Eigen::Vector3d& direction_W,
                                                    const GridSnapshot& grid, double distance_m,
                                                    float free_max_probability);

}  // namespace murmur::planning
