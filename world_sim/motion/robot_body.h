#pragma once

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/motion/poly_trajectory.h"
#include "world_sim/motion/collision_checker.h"
#include "world_sim/motion/contact_tracker.h"

namespace murmur::motion {

/// Ground-truth kinematic quadrotor: it tracks its commanded PolyTrajectory exactly, except that
/// it never passes through the world. A robot without a trajectory hovers where it is. Its
/// contacts with the world are counted by a ContactTracker (one per contact, not per step).
class RobotBody {
 public:
  /// What happened during one step().
  enum class StepStatus { kHovering, kMoved, kCollided };

  /// True state (frame W, SI units).
  struct State {
    Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();
    double yaw_rad = 0.0;
    double time_s = 0.0;  ///< simulated time of this state
    int collisions = 0;       ///< contacts begun so far (ContactTracker: one however many steps it lasts)
    bool in_contact = false;  ///< the current contact has not ended
  };

  /// The checker must outlive the body. The start should be free of contact.
  RobotBody(const CollisionChecker& checker, const Eigen::Vector3d& start_W, double start_yaw_rad,
            double start_time_s = 0.0, const ContactTracker::Config& contact = {});

  /// Replaces the tracked command (takes effect at the next step()).
  void setTrajectory(PolyTrajectory trajectory);
  /// Drops the command: the robot hovers at its current pose.
  void clearTrajectory() { trajectory_.reset(); }
  /// Advances to simulated time t_s: evaluates the command at t_s and sweeps the sphere from the
  /// previous pose. On contact the robot stops against the surface (CollisionChecker::sweep) and
  /// the command is dropped (it hovers until the next setTrajectory()). Then the contact tracker
  /// is fed with the stop and the new pose's clearance.
  StepStatus step(double t_s);

  /// True state after the last step().
  const State& state() const { return state_; }
  /// Body pose in W (x forward, y left, z up; yaw only, a kinematic flat-output model).
  Eigen::Isometry3d T_W_B() const;
  /// False after a collision or clearTrajectory() until the next setTrajectory().
  bool hasTrajectory() const { return trajectory_.has_value(); }
  /// Every contact so far, oldest first (the last one open while in_contact).
  const std::vector<Contact>& contacts() const { return contacts_.contacts(); }

 private:
  const CollisionChecker* checker_;
  std::optional<PolyTrajectory> trajectory_;
  ContactTracker contacts_;
  State state_;
};

}  // namespace murmur::motion
