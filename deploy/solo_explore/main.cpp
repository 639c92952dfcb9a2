// One robot exploring a scenario's world in-process (no DDS): the exploration bench and the
// planner's debugging tool. Prints one progress line per replan (stderr) and a JSON summary.
//   solo_explore --scenario deploy/scenarios/default.yaml --set planning.planner.mcts.iterations=500
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/config/scenario_document.h"
#include "common/util/build_info.h"
#include "deploy/map_safety/mesh_solids.h"
#include "robot_agent/mapping/gmm/gmm_file.h"
#include "deploy/solo_explore/solo_explorer.h"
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

/// Unknown cells of the planner's last grid, binned by their distance to the true surface, and
/// the views left with their gains: why exploration has not ended.
nlohmann::json diagnoseEnd(const murmur::scene::World& world, const murmur::solo::SoloConfig& config,
                           const murmur::robot_agent::PlanningNode& planner) {
  const murmur::planning::GridSnapshot& g = planner.snapshot();
  const auto& info = config.planning.planner.information;
  const murmur::motion::CollisionChecker checker(world.mesh, config.collision);
  std::array<std::int64_t, 4> by_clearance{};  // < 0.1, < 0.2, < 0.4, further (m)
  std::array<std::int64_t, 10> histogram{};
  std::int64_t unknown = 0, unobserved = 0;
  std::array<std::int64_t, 4> unobserved_by_clearance{};
  for (int z = 0; z < g.dims.z(); ++z)
    for (int y = 0; y < g.dims.y(); ++y)
      for (int x = 0; x < g.dims.x(); ++x) {
        const Eigen::Vector3i ijk(x, y, z);
        const float p = g.occupancy[static_cast<std::size_t>(g.linear(ijk))];
        if (p >= 1.0F) continue;  // fenced
        histogram[std::min<std::size_t>(9, static_cast<std::size_t>(p * 10.0F))]++;
        if (p <= info.known_free_below || p >= info.known_occupied_above) continue;
        ++unknown;
        const double c = checker.clearance(g.cellCenter_W(ijk), 0.5);
        by_clearance[c < 0.1 ? 0 : c < 0.2 ? 1 : c < 0.4 ? 2 : 3]++;
        if (p != 0.5F) continue;
        ++unobserved;
        unobserved_by_clearance[c < 0.1 ? 0 : c < 0.2 ? 1 : c < 0.4 ? 2 : 3]++;
      }
  // Obstacle cells (p > the safe set's free threshold) within 0.6 m of the last position.
  nlohmann::json near = nlohmann::json::array();
  if (!planner.currentPlan()) return {};
  const Eigen::Vector3d here = planner.currentPlan()->evaluate(planner.currentPlan()->endTime())->position_m;
  for (int z = 0; z < g.dims.z(); ++z)
    for (int y = 0; y < g.dims.y(); ++y)
      for (int x = 0; x < g.dims.x(); ++x) {
        const Eigen::Vector3d c = g.cellCenter_W({x, y, z});
        const float p = g.occupancy[static_cast<std::size_t>(g.linear({x, y, z}))];
        if ((c - here).norm() < 0.6 && p > config.planning.planner.safe_set.free_max_probability)
          near.push_back({{"d", (c - here).norm()}, {"p", p}, {"dz", c.z() - here.z()}, {"truth_clearance", checker.clearance(c, 0.5)}});
      }
  // Each view's gain on the grid as it is and on the grid with every cell inside a solid of the
  // world sealed (occupied): what it promises from rock the map lets its beams into.
  murmur::planning::GridSnapshot sealed = g;
  const std::vector<std::uint8_t> solid = murmur::map_safety::MeshSolids(world.mesh).cellMask(g.origin_W, g.resolution_m, g.dims);
  for (std::size_t i = 0; i < solid.size(); ++i)
    if (solid[i]) sealed.occupancy[i] = 1.0F;
  murmur::planning::InformationReward reward(info);
  double gain_sum = 0.0, sealed_sum = 0.0;
  nlohmann::json views = nlohmann::json::array();
  for (const auto& v : planner.library().views()) {
    const bool in_grid = g.contains(g.cellOf(v.pose.position_W));
    const double now = in_grid ? reward.view(g, v.pose) : 0.0;
    const double rock_sealed = in_grid ? reward.view(sealed, v.pose) : 0.0;
    gain_sum += now;
    sealed_sum += rock_sealed;
    views.push_back({{"pos", {v.pose.position_W.x(), v.pose.position_W.y(), v.pose.position_W.z()}},
                     {"yaw", v.pose.yaw_rad},
                     {"gain_nats", v.gain_nats},
                     {"in_grid", in_grid},
                     {"gain_on_grid_nats", now},
                     {"gain_with_solids_sealed_nats", rock_sealed}});
  }
  return {{"obstacles_near_last_plan_end", near},
          {"unknown_cells", unknown},
          {"unknown_by_surface_distance_m", {{"lt0.1", by_clearance[0]}, {"lt0.2", by_clearance[1]}, {"lt0.4", by_clearance[2]}, {"ge0.4", by_clearance[3]}}},
          {"unobserved_cells", unobserved},
          {"unobserved_by_surface_distance_m", {{"lt0.1", unobserved_by_clearance[0]}, {"lt0.2", unobserved_by_clearance[1]}, {"lt0.4", unobserved_by_clearance[2]}, {"ge0.4", unobserved_by_clearance[3]}}},
          {"p_histogram_deciles", histogram},
          {"views_in_grid_gain_nats", gain_sum},
          {"views_in_grid_gain_with_solids_sealed_nats", sealed_sum},
          {"views", views}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"solo_explore: one robot explores a scenario's world in-process; JSON summary on stdout"};
  std::string scenario_path;
  std::vector<std::string> overrides;
  int robot = 1;
  bool quiet = false;
  bool diagnose = false;
  std::string prior_gmm;
  float config_prior_initial_support = 0.0F;
  app.add_option("-s,--scenario", scenario_path, "Scenario YAML (default: built-in defaults)")->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "Override a scenario key (repeatable)");
  app.add_option("--robot", robot, "Whose start pose to use (1-based)")->check(CLI::Range(1, 64));
  app.set_version_flag("--version", murmur::util::versionLine("solo_explore"));
  app.add_flag("-q,--quiet", quiet, "No per-replan lines");
  app.add_flag("--diagnose", diagnose, "At the end: what the planner still counts as unknown, and the views left");
  app.add_option("--prior-gmm", prior_gmm,
                 "A team map (.gmm, e.g. a run's maps/robot_K.gmm) the robot holds from the start, as teammates' "
                 "components (their ids moved to robots 1001+)")
      ->check(CLI::ExistingFile);
  app.add_option("--prior-initial-support", config_prior_initial_support,
                 "The prior arrives with supports capped at this, then its true supports as updates (0: off)");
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
  murmur::solo::SoloConfig config;
  config.camera = scenario.sensor.camera;
  config.render = scenario.sensor.render;
  config.collision = scenario.sim.collision;
  config.mapping = scenario.mapping;
  config.planning = scenario.planning;
  config.duration_s = scenario.duration_s;
  config.prior_initial_support = config_prior_initial_support;
  if (!prior_gmm.empty()) {
    murmur::mapping::GmmStore prior;
    if (const auto r = murmur::mapping::GmmFile::load(prior_gmm, prior); !r.ok) {
      std::cerr << "solo_explore: " << r.message << "\n";
      return 4;
    }
    for (const auto* e : prior.all()) {
      murmur::mapping::GaussianComponent c = e->component;
      c.id = murmur::mapping::ComponentId::make(static_cast<std::uint16_t>(1000 + c.id.robot()), c.id.incarnation(),
                                                c.id.counter());
      config.prior_components.push_back(c);
    }
  }
  if (static_cast<int>(scenario.sim.start_poses.size()) >= robot) {
    const std::vector<double>& p = scenario.sim.start_poses[static_cast<std::size_t>(robot - 1)];
    config.start_W = {p.at(0), p.at(1), p.at(2)};
    config.start_yaw_rad = p.size() > 3 ? p[3] * M_PI / 180.0 : 0.0;
  } else {
    const murmur::motion::CollisionChecker checker(world.mesh, scenario.sim.collision);
    const auto starts = murmur::motion::StartPoseSampler::sampleInWorld(checker, world, robot, scenario.sim.start_seed,
                                                                        scenario.sim.start_sampler);
    if (static_cast<int>(starts.size()) < robot) {
      std::cerr << "solo_explore: no free start pose found\n";
      return 4;
    }
    config.start_W = starts[static_cast<std::size_t>(robot - 1)];
  }
  const auto progress = [&](const murmur::solo::SoloReplan& r) {
    if (quiet) return;
    std::string actions;
    for (const int a : r.actions) actions += std::to_string(a) + " ";
    std::fprintf(stderr, "t %6.1f  pos %6.2f %6.2f %5.2f yaw %5.2f  %-10s R %7.2f inf %7.2f dist %6.2f  it %5lld  views %3zu  %5.0f ms  [%s]\n",
                 r.t_s, r.position_W.x(), r.position_W.y(), r.position_W.z(), r.yaw_rad, r.status.c_str(), r.reward,
                 r.information_nats, r.distance_gain_m, static_cast<long long>(r.iterations), r.views, r.wall_ms,
                 actions.c_str());
  };
  nlohmann::json diagnosis;
  const auto finish = [&](const murmur::robot_agent::PlanningNode& planner, const murmur::mapping::SoloMap&) {
    if (diagnose) diagnosis = diagnoseEnd(world, config, planner);
  };
  const murmur::solo::SoloResult result = murmur::solo::runSolo(world, config, progress, finish);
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
  if (diagnose) out["diagnosis"] = diagnosis;
  std::cout << out.dump(2) << "\n";
  return 0;
}
