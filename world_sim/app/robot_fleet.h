#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "common/motion/poly_trajectory.h"
#include "world_sim/app/world_sim_config.h"
#include "world_sim/motion/collision_checker.h"
#include "world_sim/motion/robot_body.h"
#include "world_sim/scene/world.h"

namespace murmur::world_sim {

/// One contact of a robot with the world (motion::ContactTracker: one however many ticks it lasts).
struct CollisionEvent {
  std::uint16_t robot = 0;
  motion::Contact contact;
};

/// The team's true bodies: where each robot starts, which command it tracks, where it is.
/// Pure (no DDS, no clocks): the caller passes simulated time.
class RobotFleet {
 public:
  /// Places robots 1..count at the configured start poses, sampling the rest in free space (in
  /// the world's start region when it has one). Throws std::runtime_error naming the robot if a
  /// start pose is not free or none can be found.
  RobotFleet(const motion::CollisionChecker& checker, const BodiesSection& config, const scene::World& world, int count);

  /// Makes `robot` track `trajectory` from the next step; commands older than the last
  /// one applied (by seq) are ignored. Returns false for an unknown robot or a stale seq.
  bool command(std::uint16_t robot, std::uint32_t seq, motion::PolyTrajectory trajectory);
  /// Seq of the last command applied to `robot` (0 = none).
  std::uint32_t lastCommandSeq(std::uint16_t robot) const;
  /// Advances the given robots to simulated time t_s; returns the contacts that began in this step.
  std::vector<CollisionEvent> step(const std::vector<std::uint16_t>& robots, double t_s);

  bool contains(std::uint16_t robot) const { return bodies_.count(robot) > 0; }
  const motion::RobotBody& body(std::uint16_t robot) const { return *bodies_.at(robot).body; }
  /// Contacts of `robot` so far.
  int collisions(std::uint16_t robot) const { return bodies_.at(robot).body->state().collisions; }
  /// Contacts of the whole team so far.
  int totalCollisions() const;
  /// Every robot's contacts so far (open ones with their ticks up to now), by start time, then robot.
  std::vector<CollisionEvent> collisionEvents() const;

 private:
  struct Entry {
    std::unique_ptr<motion::RobotBody> body;
    std::uint32_t last_seq = 0;
  };
  std::map<std::uint16_t, Entry> bodies_;
};

}  // namespace murmur::world_sim
