#pragma once

#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"

namespace murmur::motion {

/// One contact of a robot body with the world (frame W, SI units).
struct Contact {
  double start_s = 0.0;                                  ///< simulated time of the step it began at
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();  ///< body centre after that step (where the world stopped it)
  double nearest_triangle_m = 0.0;                       ///< distance from that centre to the nearest triangle (CollisionChecker::clearance)
  int ticks = 0;                                         ///< steps it lasted, the first included
  bool open = true;                                      ///< the body has not left it yet
};

/// Counts contacts, not steps. A contact begins at a step where the world stopped the body or left
/// it within its radius of a triangle, and ends at the first step after which the body is farther
/// than radius + release_margin_m from every triangle; until then a body resting against a
/// surface, pushed into it again or sliding along it stays in the same contact (the margin is a
/// hysteresis: a stopped body rests within CollisionChecker::kStopResolutionM of its radius). Pure;
/// not thread-safe.
class ContactTracker {
 public:
  struct Config {
    double release_margin_m = 0.02;  ///< clearance beyond the radius that ends a contact

    template <class V>
    void visitFields(V& v) {
      v("release_margin_m", release_margin_m);
    }
    void validate(murmur::config::Issues& issues) const;
  };

  /// A tracker for a body of radius_m (> 0).
  ContactTracker(double radius_m, const Config& config);

  /// Feeds one step at simulated time t_s: the body centre p_W after it, whether the world stopped
  /// the body during it, and clearance_m, the distance from p_W to the nearest triangle (any value
  /// above radius + release_margin_m when none is that close). Returns true when a contact began.
  bool update(double t_s, const Eigen::Vector3d& p_W, bool stopped, double clearance_m);

  /// True while the current contact lasts.
  bool inContact() const { return !contacts_.empty() && contacts_.back().open; }
  /// Every contact so far, oldest first.
  const std::vector<Contact>& contacts() const { return contacts_; }
  /// The clearance at and below which update() needs an exact value: radius + release_margin_m.
  double searchM() const { return radius_m_ + config_.release_margin_m; }

 private:
  double radius_m_;
  Config config_;
  std::vector<Contact> contacts_;
};

}  // namespace murmur::motion
