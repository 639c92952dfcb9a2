#include "world_sim/motion/contact_tracker.h"

#include <cassert>

#include "world_sim/motion/collision_checker.h"

namespace murmur::motion {

void ContactTracker::Config::validate(murmur::config::Issues& issues) const {
  // Below the stop resolution a body at rest against a wall would leave its contact at once.
  issues.check(release_margin_m > CollisionChecker::kStopResolutionM && release_margin_m <= 0.5, "release_margin_m",
               "must be in (0.005, 0.5] m (above the collision checker's stop resolution)");
}

ContactTracker::ContactTracker(double radius_m, const Config& config) : radius_m_(radius_m), config_(config) {
  assert(radius_m > 0.0);
}

bool ContactTracker::update(double t_s, const Eigen::Vector3d& p_W, bool stopped, double clearance_m) {
  if (inContact()) {
    Contact& c = contacts_.back();
    if (!stopped && clearance_m > searchM()) {
      c.open = false;
      return false;
    }
    ++c.ticks;
    return false;
  }
  if (!stopped && clearance_m > radius_m_) return false;
  contacts_.push_back({t_s, p_W, clearance_m, 1, true});
  return true;
}

}  // namespace murmur::motion
