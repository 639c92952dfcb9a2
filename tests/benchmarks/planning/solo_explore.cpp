// One robot exploring a scenario's world in-process (no DDS): the exploration bench and the
// planner's debugging tool. Prints one progress line per replan (stderr) and a JSON summary.
//   solo_explore --scenario deploy/scenarios/default.yaml --set planning.planner.mcts.iterations=500
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/config/scenario_document.h"
#include "tests/support/solo_explorer.h"
#include "world_sim/app/world_sim_config.h"
#include "world_sim/motion/start_pose_sampler.h"
#include "world_sim/scene/world_config.h"

namespace {

struct SoloScenario {
  double duration_s = 120.0;
  murmur::scene::WorldConfig world;
  murmur::world_sim::SensorSection sensor;
  murmur::world_sim::BodiesSection sim;
  murmur::mapping::FrameMapper::Config mapping;
  murmur::robot_agent::PlanningSection planning;

  template <class V>
  void visitFields(V& v) {
    v("duration_s", duration_s);
    v("world", world);
    v("sensor", sensor);
    v("sim", sim);
    v("mapping", mapping);
    v("planning", planning);
  }
  void validate(murmur::config::Issues&) const {}
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"solo_explore: one robot explores a scenario's world in-process; JSON summary on stdout"};
  std::string scenario_path;
  std::vector<std::string> overrides;
  int robot = 1;
  bool quiet = false;
  app.add_option("-s,--scenario", scenario_path, "Scenario YAML (default: built-in defaults)")->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "Override a scenario key (repeatable)");
  app.add_option("--robot", robot, "Whose start pose to use (1-based)")->check(CLI::Range(1, 64));
  app.add_flag("-q,--quiet", quiet, "No per-replan lines");
  CLI11_PARSE(app, argc, argv);

  SoloScenario scenario;
  murmur::scene::World world;
  try {
    const auto doc = scenario_path.empty() ? murmur::config::ScenarioDocument::parse("{}", overrides)
                                           : murmur::config::ScenarioDocument::loadFile(scenario_path, overrides);
    doc.read(scenario);
    world = murmur::scene::loadWorld(scenario.world.resolved([&](const std::string& p) { return doc.resolvePath(p); }));
  } catch (const std::exception& e) {
    std::cerr << "solo_explore: " << e.what() << "\n";
    return 4;
  }
  murmur::testing::SoloConfig config;
  config.camera = scenario.sensor.camera;
  config.render = scenario.sensor.render;
  config.collision = scenario.sim.collision;
  config.mapping = scenario.mapping;
  config.planning = scenario.planning;
  config.duration_s = scenario.duration_s;
  if (static_cast<int>(scenario.sim.start_poses.size()) >= robot) {
    const std::vector<double>& p = scenario.sim.start_poses[static_cast<std::size_t>(robot - 1)];
    config.start_W = {p.at(0), p.at(1), p.at(2)};
    config.start_yaw_rad = p.size() > 3 ? p[3] * M_PI / 180.0 : 0.0;
  } else {
    const murmur::motion::CollisionChecker checker(world.mesh, scenario.sim.collision);
    const auto starts = murmur::motion::StartPoseSampler::sample(checker, world.bounds_W, robot, scenario.sim.start_seed,
                                                                 scenario.sim.start_sampler);
    if (static_cast<int>(starts.size()) < robot) {
      std::cerr << "solo_explore: no free start pose found\n";
      return 4;
    }
    config.start_W = starts[static_cast<std::size_t>(robot - 1)];
  }
  const auto progress = [&](const murmur::testing::SoloReplan& r) {
    if (quiet) return;
    std::string actions;
    for (const int a : r.actions) actions += std::to_string(a) + " ";
    std::fprintf(stderr, "t %6.1f  pos %6.2f %6.2f %5.2f yaw %5.2f  %-10s R %7.2f inf %7.2f dist %6.2f  it %5lld  views %3zu  %5.0f ms  [%s]\n",
                 r.t_s, r.position_W.x(), r.position_W.y(), r.position_W.z(), r.yaw_rad, r.status.c_str(), r.reward,
                 r.information_nats, r.distance_gain_m, static_cast<long long>(r.iterations), r.views, r.wall_ms,
                 actions.c_str());
  };
  const murmur::testing::SoloResult result = murmur::testing::runSolo(world, config, progress);
  double t90 = -1.0;
  const double final_reduction = result.entropy_reduction_bits.empty() ? 0.0 : result.entropy_reduction_bits.back().second;
  for (const auto& [t, bits] : result.entropy_reduction_bits)
    if (t90 < 0.0 && bits >= 0.9 * final_reduction) t90 = t;
  nlohmann::json out = {{"start", {config.start_W.x(), config.start_W.y(), config.start_W.z()}},
                        {"done", result.done},
                        {"end_s", result.end_s},
                        {"collisions", result.collisions},
                        {"path_length_m", result.path_length_m},
                        {"replans", result.replans.size()},
                        {"initial_entropy_bits", result.initial_entropy_bits},
                        {"entropy_reduction_bits", final_reduction},
                        {"entropy_reduction_fraction", final_reduction / result.initial_entropy_bits},
                        {"time_to_90pct_of_final_s", t90},
                        {"mapping_wall_s", result.mapping_wall_s},
                        {"planning_wall_s", result.planning_wall_s},
                        {"real_time_factor", result.end_s / std::max(1e-9, result.mapping_wall_s + result.planning_wall_s)}};
  std::cout << out.dump(2) << "\n";
  return 0;
}
