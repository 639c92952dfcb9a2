#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "common/motion/poly_trajectory.h"
#include "robot_agent/planning/grid_snapshot.h"

namespace murmur::planning {

/// Obstacles the robot touched without its map holding them (thin or unseen structure that
/// the GMM-refilled grid misses). A kinematic body tracks its command exactly unless the world
/// stops it, so a robot found short of its own plan has hit something: either more than stale_m
/// from where the plan is now, or on the plan's path but more than lag_s behind its time (a plan
/// that creeps, stopped at once, never gets stale_m ahead of the body). The direction is the one
/// the body tried to move in: from where it stopped to the first later sample of the plan that
/// left that point (a plan from rest has no velocity at its start).
///
/// What stopped it is not a point the robot knows, only a region: a point outside the body's
/// sphere where it stands (radius body_radius_m) but inside the sphere it would have occupied
/// had it gone on by up to reach_m along that direction. Every cell that could hold such a point
/// counts as occupied from then on, so no later plan brings the body to any point that could
/// have stopped it (docs/planning.md, "Bumper"). The region lies ahead of the stop and outside
/// the body, so the robot can back straight off the way it came: that moves it away from every
/// point of the region. Kept for the whole run in frame W; pure (no clocks, no I/O).
class ContactMap {
 public:
  struct Config {
    double body_radius_m = 0.3;   ///< the robot's body sphere (0: off)
    double reach_m = 0.15;        ///< how far into the contact the body may have gone before it was stopped (world_sim: its sweep step)
    double stale_m = 0.05;        ///< a robot this far from its plan was stopped
    double lag_s = 0.25;          ///< a robot on its plan's path this far behind the plan's time was stopped, however little the plan moved
    double lag_min_m = 0.01;      ///< ... if the plan is at least this far ahead of it (nearer: on its plan)
    double search_back_s = 3.0;   ///< how far back along the plan the stop is looked for
    double back_off_m = 0.6;      ///< a robot at a contact with nothing safe ahead backs straight off this far (beyond the safe set's reach of the marks)

    template <class V>
    void visitFields(V& v) {
      v("body_radius_m", body_radius_m);
      v("reach_m", reach_m);
      v("stale_m", stale_m);
      v("lag_s", lag_s);
      v("lag_min_m", lag_min_m);
      v("search_back_s", search_back_s);
      v("back_off_m", back_off_m);
    }
    void validate(config::Issues& issues) const;
  };

  /// One contact: where the body stopped and the way it tried to go (unit), frame W, and how
  /// many times it was stopped there going that way.
  struct Contact {
    Eigen::Vector3d stop_W;
    Eigen::Vector3d direction_W;
    int hits = 1;
  };

  /// An empty map with a valid Config.
  explicit ContactMap(Config config);

  /// Checks the robot's true position against the plan it was flying at now_s; if it fell
  /// short, records the contact (unless one like it is known) and returns true.
  bool observe(const motion::PolyTrajectory& plan, const Eigen::Vector3d& position_W, double now_s);
  /// Sets every cell of `snapshot` that could hold what stopped the body to occupied (1).
  void apply(GridSnapshot& snapshot) const;
  /// True when a cell of edge resolution_m centred at centre_W could hold a point that stopped
  /// the body at `contact`: a conservative test (every such cell passes; a few more near the
  /// region's border may).
  bool couldHold(const Contact& contact, const Eigen::Vector3d& centre_W, double resolution_m) const;
  /// The contacts whose stops are within stale_m of position_W (the robot is still there) as
  /// one: the latest stop, the mean of their directions (unit) and their hits summed. nullopt
  /// if there is none, or if the directions cancel (stopped going one way, then going back):
  /// no straight way off.
  std::optional<Contact> at(const Eigen::Vector3d& position_W) const;
  /// Times the body was stopped within stale_m of position_W, any way (repeats included).
  int hitsAt(const Eigen::Vector3d& position_W) const;
  /// The distinct contacts (a contact within stale_m of a known stop, the same way, adds a hit
  /// to it).
  const std::vector<Contact>& known() const { return known_; }
  /// Number of contacts observed (repeated ones included).
  int contacts() const { return contacts_; }
  /// The configuration in use.
  const Config& config() const { return config_; }

 private:
  Config config_;
  std::vector<Contact> known_;
  int contacts_ = 0;
};

}  // namespace murmur::planning
