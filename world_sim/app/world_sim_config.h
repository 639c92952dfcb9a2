#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "common/config/scenario_common.h"
#include "common/dds/dds_config.h"
#include "world_sim/motion/collision_checker.h"
#include "world_sim/motion/contact_tracker.h"
#include "world_sim/motion/start_pose_sampler.h"
#include "world_sim/render/camera_model.h"
#include "world_sim/render/depth_renderer.h"
#include "world_sim/scene/world_config.h"

namespace murmur::world_sim {

/// The `sensor` section: every robot's depth camera and how world_sim renders it.
struct SensorSection {
  render::CameraModel::Config camera;   ///< resolution, intrinsics, range, rate and mounting
  render::DepthRenderer::Config render;  ///< the ray caster's threads and packets, and the noise
  std::uint64_t noise_seed = 1;  ///< base seed of the depth noise (mixed with robot and tick)

  template <class V>
  void visitFields(V& v) {
    v("camera", camera);
    v("render", render);
    v("noise_seed", noise_seed);
  }
  void validate(config::Issues&) const {}
};

/// The `sim` section: robot bodies and where they start.
struct BodiesSection {
  motion::CollisionChecker::Config collision;  ///< the body robots collide with (a sphere)
  motion::ContactTracker::Config contact;  ///< when a contact with the world ends (collision events)
  /// Start poses [x, y, z, yaw_deg] per robot (robot i takes entry i-1); robots beyond the
  /// list are sampled in free space near the floor.
  std::vector<std::vector<double>> start_poses;
  motion::StartPoseSampler::Config start_sampler;  ///< where robots without a start pose start
  std::uint64_t start_seed = 7;  ///< seed of the sampled start poses (a trial's seed)
  double command_wait_s = 2.0;  ///< wall seconds to wait for a command an ack announced
  /// End the run once every live robot has reported "nothing left to explore" for this long
  /// (simulated seconds); <= 0 runs to the scenario's duration.
  double end_when_explored_s = 3.0;

  template <class V>
  void visitFields(V& v) {
    v("collision", collision);
    v("contact", contact);
    v("start_poses", start_poses);
    v("start_sampler", start_sampler);
    v("start_seed", start_seed);
    v("command_wait_s", command_wait_s);
    v("end_when_explored_s", end_when_explored_s);
  }
  void validate(config::Issues& issues) const {
    for (std::size_t i = 0; i < start_poses.size(); ++i)
      issues.check(start_poses[i].size() == 4, "start_poses[" + std::to_string(i) + "]", "expected [x, y, z, yaw_deg]");
    issues.check(command_wait_s >= 0.0, "command_wait_s", "must be >= 0");
  }
};

/// The scenario sections world_sim reads.
struct WorldSimConfig {
  config::ScenarioCommon common;
  dds::DdsConfig dds;
  scene::WorldConfig world;
  SensorSection sensor;
  BodiesSection sim;

  template <class V>
  void visitFields(V& v) {
    common.visitFields(v);
    v("dds", dds);
    v("world", world);
    v("sensor", sensor);
    v("sim", sim);
  }
  void validate(config::Issues& issues) const {
    common.validate(issues);
    const double ticks_per_frame = 1.0 / (sensor.camera.rate_hz * common.clock.tick_period_s);
    issues.check(std::abs(ticks_per_frame - std::round(ticks_per_frame)) < 1e-6 && ticks_per_frame >= 0.999,
                 "sensor.camera.rate_hz", "must divide the clock rate (1 / clock.tick_period_s) into whole ticks");
  }
  /// A camera frame every this many ticks.
  int ticksPerFrame() const { return static_cast<int>(std::lround(1.0 / (sensor.camera.rate_hz * common.clock.tick_period_s))); }
};

}  // namespace murmur::world_sim
