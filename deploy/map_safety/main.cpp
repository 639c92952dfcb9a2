// map_safety: how safe a saved map is to fly in, against the world's true geometry
// (docs/usage.md, "How safe a saved map is"). Reads the scenario, the world and the maps,
// runs map_safety::MapSafety, prints one JSON document on stdout and progress on stderr.
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/config/scenario_document.h"
#include "deploy/map_safety/component_filter.h"
#include "deploy/map_safety/map_safety.h"
#include "deploy/map_safety/report_json.h"
#include "robot_agent/app/planning_node.h"
#include "robot_agent/mapping/gmm/gmm_file.h"
#include "robot_agent/mapping/pipeline/frame_mapper.h"
#include "world_sim/app/world_sim_config.h"
#include "world_sim/scene/world_config.h"
#include "common/util/build_info.h"

namespace {

constexpr int kExitBadInput = 1;  // a file is missing, unreadable or invalid
constexpr int kExitUsage = 2;     // the command line is wrong

/// The scenario sections the tool reads, with the structs robot_agent and world_sim read them with.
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

struct Options {
  std::string scenario_path;
  std::vector<std::string> maps, at, blame, overrides;
  bool tile = false;
  int list = 0;
  murmur::map_safety::ComponentFilter filter;
};

Eigen::Vector3d parsePoint(const std::string& option, const std::string& s) {
  Eigen::Vector3d p;
  char c1 = 0, c2 = 0;
  std::istringstream in(s);
  if (!(in >> p.x() >> c1 >> p.y() >> c2 >> p.z()) || c1 != ',' || c2 != ',' || !(in >> std::ws).eof())
    throw CLI::ValidationError(option, "wants x,y,z in metres, got '" + s + "'");
  return p;
}

void addOptions(CLI::App& app, Options& o) {
  app.add_option("-s,--scenario", o.scenario_path, "The run's scenario (RUN/scenario.yaml): world, sim.collision, mapping, planning")
      ->required();
  app.add_option("--map", o.maps, "A saved map (RUN/maps/robot_K.gmm); repeat it to measure several maps as one store")
      ->required();
  app.add_option("--at", o.at, "Measure a local grid centred here, x,y,z m, and report both clearances there (repeatable)");
  app.add_flag("--tile", o.tile, "Also cover the geofence with local grids whose counted interiors meet edge to edge");
  app.add_option("--list", o.list, "List up to this many colliding safe cells per grid (z-major order)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--blame", o.blame, "List the components whose sampled beams cross the cell at x,y,z m (repeatable)");
  app.add_option("--only-robot", o.filter.only_robot, "Keep only the components robot K made (its own map, without its teammates')")
      ->check(CLI::Range(1, 65535));
  app.add_flag("--drop-no-return", o.filter.drop_no_return, "Leave out the no-return (free-space only) components");
  app.add_option("--drop-thicker-than", o.filter.drop_thicker_than_m,
                 "Leave out surface components whose thinnest 1-sigma semi-axis exceeds this, m (0: keep all)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--set", o.overrides, "Override a scenario key (repeatable), e.g. mapping.mc.truncate_sigma=2");
}

/// The tool's inputs, read from the files the options name; throws std::runtime_error naming the file.
struct Inputs {
  SafetyScenario scenario;
  murmur::scene::World world;
  murmur::mapping::GmmStore store;
  std::size_t left_out = 0;
};

Inputs load(const Options& o) {
  Inputs in;
  const auto doc = murmur::config::ScenarioDocument::loadFile(o.scenario_path, o.overrides);  // names the file
  try {
    doc.read(in.scenario);
  } catch (const std::exception& e) {
    throw std::runtime_error("scenario " + o.scenario_path + ": " + e.what());
  }
  try {
    in.world = murmur::scene::loadWorld(in.scenario.world.resolved([&](const std::string& p) { return doc.resolvePath(p); }));
  } catch (const std::exception& e) {
    throw std::runtime_error("the world of " + o.scenario_path + ": " + e.what());
  }
  if (in.world.mesh.triangleCount() == 0) throw std::runtime_error("the world of " + o.scenario_path + " has no triangles");
  in.store = murmur::mapping::GmmStore(in.scenario.mapping.store);
  for (const std::string& path : o.maps) {
    murmur::mapping::GmmStore one(in.scenario.mapping.store);
    if (const auto r = murmur::mapping::GmmFile::load(path, one); !r.ok) throw std::runtime_error("cannot read map: " + r.message);
    in.left_out += murmur::map_safety::mergeFiltered(one, o.filter, in.store);
  }
  return in;
}

int run(const Options& o) {
  murmur::map_safety::Request request;
  for (const std::string& s : o.at) request.at_W.push_back(parsePoint("--at", s));
  for (const std::string& s : o.blame) request.blame_W.push_back(parsePoint("--blame", s));
  request.tile = o.tile;
  request.list = o.list;
  const Inputs in = load(o);
  const SafetyScenario& s = in.scenario;
  murmur::map_safety::MapSafety::Config config;
  config.grid = s.mapping.grid;
  config.mc = s.mapping.mc;
  config.safe = s.planning.planner.safe_set;
  config.body = s.sim.collision;
  config.fence_min_m = s.planning.geofence_min_m;
  config.fence_max_m = s.planning.geofence_max_m;
  murmur::config::Issues issues;
  config.validate(issues);
  for (const auto& issue : issues.all()) throw std::runtime_error(o.scenario_path + ": " + issue.key + " " + issue.reason);
  if (o.tile && !config.hasFence())
    throw std::runtime_error("--tile needs planning.geofence_min_m / geofence_max_m in " + o.scenario_path);

  const murmur::map_safety::MapSafety safety(in.world.mesh, config);
  const auto progress = [](const murmur::map_safety::BoxReport& b, std::size_t i, std::size_t n) {
    std::fprintf(stderr, "map_safety: box %zu/%zu at (%.2f, %.2f, %.2f): %lld safe cells, %lld colliding\n", i + 1, n,
                 b.centre_W.x(), b.centre_W.y(), b.centre_W.z(), b.counts.safe, b.counts.colliding_safe);
  };
  const murmur::map_safety::Report report = safety.measure(in.store, request, progress);
  std::cout << murmur::map_safety::reportJson(report, safety, in.left_out, o.list).dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "map_safety: how safe a saved map is to fly in. Refills the robot's local grid from the maps as the robot "
      "does (MC ray tracing with its seed), builds the planner's safe set on it (geofence, collision radius) and "
      "checks every cell against the world's mesh: a colliding safe cell is one the planner lets the body's centre "
      "occupy where the body touches a surface or sits inside a solid. Prints one JSON document on stdout."};
  app.set_version_flag("--version", murmur::util::versionLine("map_safety"));
  app.footer(
      "Exit status: 0 measured, 1 a scenario, world or map file is missing or invalid, 2 bad command line.\n"
      "Example (the map robot 1 saved, around a contact and over the whole geofence):\n"
      "  map_safety -s RUN/scenario.yaml --map RUN/maps/robot_1.gmm --at 24.54,-4.69,2.70 --tile");
  Options options;
  addOptions(app, options);
  try {
    app.parse(argc, argv);
    if (options.at.empty() && options.blame.empty() && !options.tile)
      throw CLI::ValidationError("nothing to measure: give --at, --tile or --blame");
    return run(options);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "map_safety: " << e.what() << "\n";
    return kExitBadInput;
  }
}
