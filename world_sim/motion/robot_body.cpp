#include "world_sim/motion/robot_body.h"

namespace murmur::motion {

RobotBody::RobotBody(const CollisionChecker& checker, const Eigen::Vector3d& start_W, double start_yaw_rad,
                     double start_time_s, const ContactTracker::Config& contact)
    : checker_(&checker), contacts_(checker.config().radius_m, contact) {
  state_.position_W = start_W;
  state_.yaw_rad = start_yaw_rad;
  state_.time_s = start_time_s;
}

void RobotBody::setTrajectory(PolyTrajectory trajectory) {
  if (trajectory.empty()) {
    trajectory_.reset();
  } else {
    trajectory_ = std::move(trajectory);
  }
}

RobotBody::StepStatus RobotBody::step(double t_s) {
  state_.time_s = t_s;
  const std::optional<FlatState> target = trajectory_ ? trajectory_->evaluate(t_s) : std::nullopt;
  StepStatus status = StepStatus::kHovering;
  if (!target) {
    state_.velocity_W.setZero();
  } else if (const CollisionChecker::SweepResult sweep = checker_->sweep(state_.position_W, target->position_m); sweep.collided) {
    state_.position_W = sweep.last_free_W;
    state_.velocity_W.setZero();
    trajectory_.reset();
    status = StepStatus::kCollided;
  } else {
    state_.position_W = target->position_m;
    state_.velocity_W = target->velocity_mps;
    state_.yaw_rad = target->yaw_rad;
    status = StepStatus::kMoved;
  }
  const double clearance = checker_->clearance(state_.position_W, contacts_.searchM());  // exact up to there, larger beyond
  contacts_.update(t_s, state_.position_W, status == StepStatus::kCollided, clearance);
  state_.collisions = static_cast<int>(contacts_.contacts().size());
  state_.in_contact = contacts_.inContact();
  return status;
}

Eigen::Isometry3d RobotBody::T_W_B() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(state_.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = state_.position_W;
  return T;
}

}  // namespace murmur::motion
