// How safe a saved team map is to fly in, against the world's true geometry: the local grid is
// refilled from the map (MC ray tracing, as the robot does), the planner's safe set is built
// on it, and every cell the planner would let the robot's centre occupy is checked against the
// mesh. A "colliding safe cell" is one the safe set calls safe while the robot's body sphere
// there would touch the world: the map told the planner free space where a surface is.
//   map_safety --scenario RUN/scenario.yaml --map RUN/maps/robot_1.gmm
//              [--at 24.54,-4.69,2.70] [--tile] [--set mapping.mc.KEY=V] [--drop-no-return]
// Prints one JSON document (per box: safe cells, colliding safe cells, free cells inside a
// surface, the safe set's clearance at the box's centre and the true one) and a total.
#include <cstdio>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "common/config/scenario_document.h"
#include "robot_agent/app/robot_agent_config.h"
#include "robot_agent/mapping/gmm/gmm_file.h"
#include "robot_agent/mapping/pipeline/frame_mapper.h"
#include "tests/support/map_safety.h"
#include "world_sim/app/world_sim_config.h"
#include "world_sim/scene/world_config.h"

namespace {

struct SafetyScenario {
  murmur::scene::WorldConfig world;
  murmur::world_sim::BodiesSection sim;
  murmur::mapping::FrameMapper::Config mapping;
  murmur::robot_agent::PlanningSection planning;

  template <class V>
  void visitFields(V& v) {
    v("world", world);
    v("sim", sim);
    v("mapping", mapping);
    v("planning", planning);
  }
  void validate(murmur::config::Issues&) const {}
};

Eigen::Vector3d parsePoint(const std::string& s) {
  Eigen::Vector3d p;
  char c1 = 0, c2 = 0;
  std::istringstream in(s);
  if (!(in >> p.x() >> c1 >> p.y() >> c2 >> p.z()) || c1 != ',' || c2 != ',')
    throw std::invalid_argument("--at wants x,y,z in metres, got '" + s + "'");
  return p;
}

nlohmann::json counts(const murmur::testing::MapSafetyBox& b) {
  return {{"cells_counted", b.counted},
          {"free_cells", b.free},
          {"free_cells_in_a_surface", b.free_in_surface},
          {"safe_cells", b.safe},
          {"colliding_safe_cells", b.colliding_safe}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"map_safety: how many cells a saved map lets the planner fly into that touch the world; JSON on stdout"};
  std::string scenario_path;
  std::vector<std::string> maps, at, overrides, blame;
  bool tile = false, drop_no_return = false;
  int list = 0;
  int only_robot = 0;
  double drop_thicker_m = 0.0;
  app.add_option("-s,--scenario", scenario_path, "Scenario YAML of the run (world, mapping, planning)")->required()->check(CLI::ExistingFile);
  app.add_option("--map", maps, "Saved maps (.gmm, a run's maps/robot_K.gmm); several are one store")->required()->check(CLI::ExistingFile);
  app.add_option("--at", at, "A local grid centred here, x,y,z m (repeatable)");
  app.add_flag("--tile", tile, "Also cover the geofence with local grids (their counted interiors edge to edge)");
  app.add_option("--list", list, "List up to this many colliding safe cells per box (z-major order)")->check(CLI::NonNegativeNumber);
  app.add_option("--blame", blame, "List the components whose sampled beams cross the cell at x,y,z m (repeatable)");
  app.add_option("--drop-thicker-than", drop_thicker_m,
                 "Leave out surface components whose thinnest 1-sigma semi-axis exceeds this, m (0: keep all)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--only-robot", only_robot, "Keep only the components robot K made (its own map, without its teammates')")
      ->check(CLI::Range(1, 65535));
  app.add_flag("--drop-no-return", drop_no_return, "Leave out the no-return (free-space only) components");
  app.add_option("--set", overrides, "Override a scenario key (repeatable), e.g. mapping.mc.truncate_sigma=2");
  CLI11_PARSE(app, argc, argv);

  SafetyScenario scenario;
  murmur::scene::World world;
  std::vector<Eigen::Vector3d> centres, blamed;
  try {
    const auto doc = murmur::config::ScenarioDocument::loadFile(scenario_path, overrides);
    doc.read(scenario);
    world = murmur::scene::loadWorld(scenario.world.resolved([&](const std::string& p) { return doc.resolvePath(p); }));
    for (const std::string& s : at) centres.push_back(parsePoint(s));
    for (const std::string& s : blame) blamed.push_back(parsePoint(s));
  } catch (const std::exception& e) {
    std::cerr << "map_safety: " << e.what() << "\n";
    return 4;
  }
  murmur::testing::MapSafetyConfig config;
  config.grid = scenario.mapping.grid;
  config.mc = scenario.mapping.mc;
  config.safe = scenario.planning.planner.safe_set;
  config.fence_min_m = scenario.planning.geofence_min_m;
  config.fence_max_m = scenario.planning.geofence_max_m;
  if (tile) {
    if (!config.hasFence()) {
      std::cerr << "map_safety: --tile needs planning.geofence_min_m / geofence_max_m in the scenario\n";
      return 4;
    }
    for (const Eigen::Vector3d& c : murmur::testing::tileFence(config)) centres.push_back(c);
  }
  if (centres.empty() && blamed.empty()) {
    std::cerr << "map_safety: nothing to measure: give --at, --tile or --blame\n";
    return 4;
  }

  murmur::mapping::GmmStore store(scenario.mapping.store);
  std::size_t left_out = 0;
  for (const std::string& path : maps) {
    murmur::mapping::GmmStore one(scenario.mapping.store);
    if (const auto r = murmur::mapping::GmmFile::load(path, one); !r.ok) {
      std::cerr << "map_safety: " << r.message << "\n";
      return 4;
    }
    for (const auto* e : one.all()) {
      const murmur::mapping::GaussianComponent& c = e->component;
      const auto thinnest_m = [&c] {
        return std::sqrt(std::max(0.0F, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f>(c.covariance).eigenvalues()(0)));
      };
      const bool thick = drop_thicker_m > 0.0 && c.in_range && thinnest_m() > drop_thicker_m;
      const bool other_robot = only_robot > 0 && c.id.robot() != only_robot;
      if (thick || other_robot || (drop_no_return && !c.in_range)) {
        ++left_out;
        continue;
      }
      if (store.insert(c) != murmur::mapping::GmmStore::Status::kOk) ++left_out;  // a duplicate id across maps
    }
  }

  const murmur::motion::CollisionChecker checker(world.mesh, scenario.sim.collision);
  murmur::testing::MapSafetyBox total;
  nlohmann::json boxes = nlohmann::json::array();
  for (std::size_t b = 0; b < centres.size(); ++b) {
    const murmur::testing::MapSafetyBox box = murmur::testing::measureMapSafety(store, checker, config, centres[b], list);
    nlohmann::json j = counts(box);
    j["centre_m"] = {box.centre_W.x(), box.centre_W.y(), box.centre_W.z()};
    j["components_traced"] = box.traced.components;
    j["beams"] = box.traced.beams;
    if (b < at.size()) {
      j["safe_set_clearance_m"] = box.believed_clearance_m ? nlohmann::json(*box.believed_clearance_m) : nlohmann::json(nullptr);
      j["true_clearance_m"] = box.true_clearance_m;
    }
    if (list > 0) {
      nlohmann::json cells = nlohmann::json::array();
      for (const auto& c : box.listed)
        cells.push_back({{"cell_m", {c.centre_W.x(), c.centre_W.y(), c.centre_W.z()}},
                         {"p", c.p},
                         {"safe_set_clearance_m", c.believed_clearance_m},
                         {"true_clearance_m", c.true_clearance_m}});
      j["colliding_safe_cells_listed"] = cells;
    }
    boxes.push_back(j);
    total.counted += box.counted;
    total.free += box.free;
    total.free_in_surface += box.free_in_surface;
    total.safe += box.safe;
    total.colliding_safe += box.colliding_safe;
    std::fprintf(stderr, "map_safety: box %zu/%zu at (%.1f, %.1f, %.1f): %lld safe cells, %lld colliding\n", b + 1,
                 centres.size(), box.centre_W.x(), box.centre_W.y(), box.centre_W.z(), box.safe, box.colliding_safe);
  }
  nlohmann::json blames = nlohmann::json::array();
  for (const Eigen::Vector3d& p : blamed) {
    nlohmann::json list_j = nlohmann::json::array();
    for (const murmur::testing::CellBlame& b : murmur::testing::blameCell(store, config, p)) {
      const auto& c = b.component;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(c.covariance);
      const Eigen::Vector3f sd = eig.eigenvalues().cwiseMax(0.0F).cwiseSqrt();
      list_j.push_back({{"robot", c.id.robot()},
                        {"id", c.id.value},
                        {"in_range", c.in_range},
                        {"support", c.support},
                        {"misses", b.misses},
                        {"hits", b.hits},
                        {"origin_m", {c.origin_W.x(), c.origin_W.y(), c.origin_W.z()}},
                        {"mean_m", {c.mean_W.x(), c.mean_W.y(), c.mean_W.z()}},
                        {"sigma_m", {sd.x(), sd.y(), sd.z()}}});
    }
    blames.push_back({{"cell_at_m", {p.x(), p.y(), p.z()}}, {"components", list_j}});
  }
  const nlohmann::json out = {{"components", store.size()},
                              {"blame", blames},
                              {"components_left_out", left_out},
                              {"body_radius_m", checker.config().radius_m},
                              {"collision_radius_m", config.safe.collision_radius_m},
                              {"boxes", boxes},
                              {"total", counts(total)}};
  std::cout << out.dump(2) << "\n";
  return 0;
}
