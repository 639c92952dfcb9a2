#include "world_sim/app/robot_fleet.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "world_sim/motion/start_pose_sampler.h"

namespace murmur::world_sim {
namespace {

std::string describe(const Eigen::Vector3d& p) {
  return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")";
}

}  // namespace

RobotFleet::RobotFleet(const motion::CollisionChecker& checker, const BodiesSection& config, const scene::World& world,
                       int count) {
  const int given = std::min<int>(count, static_cast<int>(config.start_poses.size()));
  std::vector<Eigen::Vector3d> sampled;
  if (count > given) {
    sampled = motion::StartPoseSampler::sampleInWorld(checker, world, count - given, config.start_seed, config.start_sampler);
    if (static_cast<int>(sampled.size()) < count - given)
      throw std::runtime_error("found free start positions for only " + std::to_string(given + sampled.size()) + " of " +
                               std::to_string(count) + " robots; give sim.start_poses or relax sim.start_sampler");
  }
  for (int i = 0; i < count; ++i) {
    const auto robot = static_cast<std::uint16_t>(i + 1);
    Eigen::Vector3d p;
    double yaw_rad = 0.0;
    if (i < given) {
      const std::vector<double>& pose = config.start_poses[static_cast<std::size_t>(i)];
      p = {pose[0], pose[1], pose[2]};
      yaw_rad = pose[3] * M_PI / 180.0;
      if (!checker.isFree(p))
        throw std::runtime_error("start pose of robot " + std::to_string(robot) + " at " + describe(p) +
                                 " is not free (robot radius " + std::to_string(checker.config().radius_m) + " m)");
    } else {
      p = sampled[static_cast<std::size_t>(i - given)];
      yaw_rad = 0.0;
    }
    bodies_[robot].body = std::make_unique<motion::RobotBody>(checker, p, yaw_rad, 0.0, config.contact);
  }
}

bool RobotFleet::command(std::uint16_t robot, std::uint32_t seq, motion::PolyTrajectory trajectory) {
  auto it = bodies_.find(robot);
  if (it == bodies_.end() || seq <= it->second.last_seq) return false;
  it->second.last_seq = seq;
  it->second.body->setTrajectory(std::move(trajectory));
  return true;
}

std::uint32_t RobotFleet::lastCommandSeq(std::uint16_t robot) const {
  auto it = bodies_.find(robot);
  return it == bodies_.end() ? 0 : it->second.last_seq;
}

std::vector<CollisionEvent> RobotFleet::step(const std::vector<std::uint16_t>& robots, double t_s) {
  std::vector<CollisionEvent> events;
  for (std::uint16_t robot : robots) {
    auto it = bodies_.find(robot);
    if (it == bodies_.end()) continue;
    motion::RobotBody& body = *it->second.body;
    const std::size_t before = body.contacts().size();
    body.step(t_s);
    if (body.contacts().size() > before) events.push_back({robot, body.contacts().back()});
  }
  return events;
}

int RobotFleet::totalCollisions() const {
  int total = 0;
  for (const auto& [robot, entry] : bodies_) total += entry.body->state().collisions;
  return total;
}

std::vector<CollisionEvent> RobotFleet::collisionEvents() const {
  std::vector<CollisionEvent> events;
  for (const auto& [robot, entry] : bodies_)
    for (const motion::Contact& c : entry.body->contacts()) events.push_back({robot, c});
  std::stable_sort(events.begin(), events.end(),
                   [](const CollisionEvent& a, const CollisionEvent& b) { return a.contact.start_s < b.contact.start_s; });
  return events;
}

}  // namespace murmur::world_sim
