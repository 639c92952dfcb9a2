#include "deploy/solo_explore/solo_explorer.h"

#include "common/util/steady_clock.h"
#include "world_sim/motion/robot_body.h"

namespace murmur::solo {
namespace {

double wallSeconds() { return util::steadySeconds(); }

}  // namespace

SoloResult runSolo(const scene::World& world, const SoloConfig& config,
                   const std::function<void(const SoloReplan&)>& on_replan,
                   const std::function<void(const robot_agent::PlanningNode&, const mapping::SoloMap&)>& on_finish) {
  SoloResult result;
  const render::CameraModel camera = render::CameraModel::fromConfig(config.camera);
  render::DepthRenderer renderer(world.mesh, config.render);
  const motion::CollisionChecker checker(world.mesh, config.collision);
  motion::RobotBody body(checker, config.start_W, config.start_yaw_rad, 0.0);
  mapping::SoloMap mapper(config.mapping, 1, 1, wallSeconds);
  robot_agent::PlanningNode planner(config.planning, config.mapping.grid, 1, 1, 0x5eedULL);
  monitor::EvaluationGrid evaluation(world.bounds_W, config.evaluation);
  result.initial_entropy_bits = evaluation.initialEntropyBits();

  std::vector<std::uint16_t> depth(camera.pixelCount());
  Eigen::Vector3d last_W = config.start_W;
  if (!config.prior_components.empty()) {
    mapper.slideTo(config.start_W, 1);
    std::vector<mapping::GaussianComponent> first = config.prior_components;
    if (config.prior_initial_support > 0.0F)
      for (mapping::GaussianComponent& c : first) c.support = std::min(c.support, config.prior_initial_support);
    mapper.insert(first, 1);
    for (const mapping::GaussianComponent& c : config.prior_components) mapper.raiseSupport(c.id, c.support, 1);
  }
  const int ticks = static_cast<int>(config.duration_s / config.tick_s + 0.5);
  for (int tick = 0; tick <= ticks; ++tick) {
    const double t_s = tick * config.tick_s;
    body.step(t_s);
    result.path_length_m += (body.state().position_W - last_W).norm();
    last_W = body.state().position_W;
    const Eigen::Isometry3d T_W_B = body.T_W_B();
    const Eigen::Isometry3d T_W_C = T_W_B * camera.T_B_C;
    renderer.render(camera, T_W_C, depth, static_cast<std::uint64_t>(tick));

    const sensor::DepthImage image{camera, depth, T_W_C};
    const double map_start = wallSeconds();
    mapper.process(image, T_W_B.translation(), 1);
    result.mapping_wall_s += wallSeconds() - map_start;
    planner.observe(image, T_W_B.translation(), t_s);

    evaluation.integrate(image);
    result.entropy_reduction_bits.emplace_back(t_s, evaluation.entropyReductionBits());
    result.end_s = t_s;

    if (!planner.dueAt(t_s)) continue;
    const double yaw = std::atan2(T_W_B.linear()(1, 0), T_W_B.linear()(0, 0));
    const double plan_start = wallSeconds();
    const robot_agent::ReplanOutcome outcome = planner.replan(mapper.grid(), T_W_B.translation(), yaw, t_s);
    if (outcome.pending) {  // the search runs on the worker while the frames go on
      result.planning_wall_s += wallSeconds() - plan_start;
      continue;
    }
    SoloReplan r;
    r.t_s = t_s;
    r.position_W = T_W_B.translation();
    r.yaw_rad = yaw;
    r.status = planning::toString(outcome.status);
    r.information_nats = outcome.information_nats;
    r.distance_gain_m = outcome.distance_gain_m;
    r.actions = outcome.actions;
    r.reward = outcome.reward;
    r.iterations = outcome.iterations;
    r.views = planner.views();
    r.wall_ms = 1000.0 * (wallSeconds() - plan_start);
    result.planning_wall_s += r.wall_ms / 1000.0;
    result.replans.push_back(r);
    if (on_replan) on_replan(r);
    if (outcome.command) body.setTrajectory(*outcome.command);
    if (outcome.status == planning::PlannerStatus::kNothingToGain) {
      result.done = true;
      if (config.stop_when_done) break;
    }
  }
  result.collisions = body.state().collisions;
  planner.finishSearch();  // the library belongs to the worker while a search runs
  if (on_finish) on_finish(planner, mapper);
  return result;
}

}  // namespace murmur::solo
