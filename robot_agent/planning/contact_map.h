#pragma once

#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "common/motion/poly_trajectory.h"
#include "robot_agent/planning/grid_snapshot.h"

namespace murmur::planning {

/// Obstacles the robot touched without its map holding them (thin or unseen structure that
/// the GMM-refilled grid misses). A kinematic body tracks its command exactly unless the world
/// stops it, so a robot found short of its own plan has hit something: the obstacle lies just
/// ahead along the plan's direction of travel at the point where it stopped. Those cells count
/// as occupied from then on, so the planner never presses into the same obstacle again. The
/// direction is the one the body tried to move in: from where it stopped to the first later
/// sample of the plan that left that point (a plan from rest has no velocity at its start).
/// Kept for the whole run as balls in frame W; pure (no clocks, no I/O).
class ContactMap {
 public:
  struct Config {
    double offset_m = 0.55;   ///< centre of the marked ball ahead of the robot's centre (its nearest cells stay beyond the escape radius)
    double radius_m = 0.1;    ///< radius of the marked ball (0: off)
    double stale_m = 0.05;    ///< a robot this far from its plan was stopped
    double search_back_s = 3.0;   ///< how far back along the plan the stop is looked for

    template <class V>
    void visitFields(V& v) {
      v("offset_m", offset_m);
      v("radius_m", radius_m);
      v("stale_m", stale_m);
      v("search_back_s", search_back_s);
    }
    void validate(config::Issues& issues) const;
  };

  /// An empty map with a valid Config.
  explicit ContactMap(Config config);

  /// Checks the robot's true position against the plan it was flying at now_s; if it fell
  /// short, marks the ball ahead of it and returns true.
  bool observe(const motion::PolyTrajectory& plan, const Eigen::Vector3d& position_W, double now_s);
  /// Sets every cell of `snapshot` whose centre lies in a marked ball to occupied (1).
  void apply(GridSnapshot& snapshot) const;
  /// Centres of the marked balls (frame W); a contact within radius_m of a marked centre
  /// adds none.
  const std::vector<Eigen::Vector3d>& centres_W() const { return centres_W_; }
  /// Number of contacts observed (repeated ones included).
  int contacts() const { return contacts_; }
  /// The configuration in use.
  const Config& config() const { return config_; }

 private:
  Config config_;
  std::vector<Eigen::Vector3d> centres_W_;
  int contacts_ = 0;
};

}  // namespace murmur::planning
