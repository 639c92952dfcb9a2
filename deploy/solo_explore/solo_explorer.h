#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "monitor/evaluation/evaluation_grid.h"
#include "robot_agent/app/planning_node.h"
#include "robot_agent/mapping/pipeline/solo_map.h"
#include "world_sim/motion/collision_checker.h"
#include "world_sim/render/camera_model.h"
#include "world_sim/render/depth_renderer.h"
#include "world_sim/scene/world.h"

namespace murmur::solo {

/// One robot exploring in-process: the same cores as world_sim, robot_agent and the monitor's
/// evaluation grid, stepped in lockstep without DDS (tests and the exploration bench).
struct SoloConfig {
  render::CameraModel::Config camera;
  render::DepthRenderer::Config render;
  motion::CollisionChecker::Config collision;
  mapping::FrameMapper::Config mapping;
  robot_agent::PlanningSection planning;
  monitor::EvaluationGrid::Config evaluation;
  Eigen::Vector3d start_W = Eigen::Vector3d(0.0, 0.0, 1.0);
  double start_yaw_rad = 0.0;
  double tick_s = 0.1;          ///< simulated time per frame
  double duration_s = 120.0;    ///< stop here at the latest
  bool stop_when_done = true;   ///< stop at the first "nothing to gain"
  /// Teammates' components the robot holds from the start (ray traced like remote ones).
  std::vector<mapping::GaussianComponent> prior_components;
  /// If > 0: the prior arrives with supports capped here, then its true supports as updates.
  float prior_initial_support = 0.0F;
};

/// One replan of the run.
struct SoloReplan {
  double t_s = 0.0;
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  std::string status;
  double information_nats = 0.0;
  double distance_gain_m = 0.0;
  std::vector<int> actions;
  double reward = 0.0;
  std::int64_t iterations = 0;
  std::size_t views = 0;
  double wall_ms = 0.0;
};

/// What happened.
struct SoloResult {
  std::vector<SoloReplan> replans;
  std::vector<std::pair<double, double>> entropy_reduction_bits;  ///< (t, evaluation-grid reduction) per frame
  double initial_entropy_bits = 0.0;
  int collisions = 0;
  bool done = false;          ///< the planner reported nothing to gain
  double end_s = 0.0;         ///< simulated time reached
  double path_length_m = 0.0;
  double mapping_wall_s = 0.0;
  double planning_wall_s = 0.0;
};

/// Runs one robot in `world` from config.start_W until done or duration_s. `on_replan`
/// (optional) sees every replan as it happens (progress output).
/// `on_finish` (optional) inspects the planner and mapper at the end (diagnostics).
SoloResult runSolo(const scene::World& world, const SoloConfig& config,
                   const std::function<void(const SoloReplan&)>& on_replan = {},
                   const std::function<void(const robot_agent::PlanningNode&, const mapping::SoloMap&)>& on_finish = {});

}  // namespace murmur::solo
