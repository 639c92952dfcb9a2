#include <iostream>

#include <CLI/CLI.hpp>

#include "common/cli/process_options.h"
#include "common/logging/logging.h"
#include "common/util/shutdown.h"
#include "world_sim/app/world_sim_app.h"
#include "world_sim/tools/world_tools.h"
#include "common/util/build_info.h"

namespace {

using namespace murmur;

/// --world and --model-path, shared by the tools.
void addWorldOptions(CLI::App& cmd, std::string& world, std::vector<std::string>& model_paths, std::uint64_t& seed) {
  cmd.add_option("--world,-w", world, "World: a Gazebo .world/.sdf file, a mesh file, 'procedural' (the warehouse), 'office' or 'tunnels'")
      ->capture_default_str();
  cmd.add_option("--model-path", model_paths, "Folder searched for model://NAME (repeatable, like GAZEBO_MODEL_PATH)");
  cmd.add_option("--seed", seed, "Seed of the procedural warehouse, office or tunnels")->capture_default_str();
}

scene::WorldConfig worldFrom(const std::string& world, const std::vector<std::string>& model_paths, std::uint64_t seed) {
  scene::WorldConfig config = scene::worldConfigFromPath(world);
  config.model_paths = model_paths;
  config.procedural.seed = seed;
  config.office.seed = seed;
  config.tunnels.seed = seed;
  return config;
}

int runSimulation(const cli::ProcessOptions& options) {
  world_sim::WorldSimConfig config;
  const config::ScenarioDocument scenario = cli::loadScenario(options);
  scenario.read(config);
  config.world = config.world.resolved([&](const std::string& p) { return scenario.resolvePath(p); });
  if (options.check_only) {
    std::cout << config::ScenarioDocument::effective(config) << "\n";
    return 0;
  }
  auto log = logging::makeProcessLogger("world_sim", "world_sim", options.log_level);
  log->info("effective configuration:\n{}", config::ScenarioDocument::effective(config));
  util::Shutdown::installSignalHandlers();
  world_sim::WorldSimApp sim(config, log);
  const world_sim::RunOutcome outcome = sim.run();
  if (!options.run_dir.empty()) cli::writeJson(options.run_dir + "/world_sim.json", sim.summary());
  log->info("finished: {}", sim.summary()["outcome"].get<std::string>());
  return outcome == world_sim::RunOutcome::kNoRobots ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"world_sim: the simulated world (clock, depth cameras, robot motion).\n"
               "Without a subcommand it runs the scenario's simulation; the subcommands are tools."};
  app.set_version_flag("--version", util::versionLine("world_sim"));
  app.require_subcommand(0, 1);
  cli::ProcessOptions options;
  cli::addProcessOptions(app, options);

  std::string world = "procedural";
  std::vector<std::string> model_paths;
  std::uint64_t seed = 1;

  tools::RenderDepthOptions render;
  std::string pose = "0,0,1,0";
  CLI::App* render_cmd = app.add_subcommand("render", "Render one depth image (16-bit PNG in mm, plus a colour preview)");
  addWorldOptions(*render_cmd, world, model_paths, seed);
  render_cmd->add_option("--pose", pose, "Body pose x,y,z,yaw_deg in the world frame")->capture_default_str();
  render_cmd->add_option("--out,-o", render.out_path, "16-bit depth PNG")->capture_default_str();
  render_cmd->add_option("--preview", render.preview_path, "Colourised preview PNG (default: <out>_preview.png)");
  render_cmd->add_option("--width", render.camera.width, "Pixels")->capture_default_str();
  render_cmd->add_option("--height", render.camera.height, "Pixels")->capture_default_str();
  render_cmd->add_option("--hfov-deg", render.camera.hfov_deg, "Horizontal field of view")->capture_default_str();
  render_cmd->add_option("--max-range-m", render.camera.max_range_m, "Returns beyond are 0")->capture_default_str();
  render_cmd->add_option("--pitch-down-deg", render.camera.mount_pitch_down_deg, "Camera tilt")->capture_default_str();
  render_cmd->add_option("--threads", render.threads, "Render threads")->capture_default_str();

  tools::WorldInfoOptions info;
  CLI::App* info_cmd = app.add_subcommand("info", "Print a world's bounding box, triangle and model counts");
  addWorldOptions(*info_cmd, world, model_paths, seed);
  info_cmd->add_flag("--models", info.list_models, "Also list every model placement");

  tools::TopDownOptions topdown;
  CLI::App* topdown_cmd = app.add_subcommand("topdown", "Write a top-down height map of a world");
  addWorldOptions(*topdown_cmd, world, model_paths, seed);
  topdown_cmd->add_option("--out,-o", topdown.out_path, "Colourised PNG")->capture_default_str();
  topdown_cmd->add_option("--heights", topdown.heights_path, "Optional 16-bit PNG of heights in mm");
  topdown_cmd->add_option("--resolution-m", topdown.resolution_m, "Cell edge")->capture_default_str();
  topdown_cmd->add_option("--ceiling-m", topdown.ceiling_m, "Look down from this height (default: above everything)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (render_cmd->parsed()) {
      render.world = worldFrom(world, model_paths, seed);
      if (!tools::parsePose(pose, render)) {
        std::cerr << "world_sim render: --pose must be x,y,z,yaw_deg, got '" << pose << "'\n";
        return 2;
      }
      return tools::renderDepthTool(render, std::cout, std::cerr);
    }
    if (info_cmd->parsed()) {
      info.world = worldFrom(world, model_paths, seed);
      return tools::worldInfoTool(info, std::cout, std::cerr);
    }
    if (topdown_cmd->parsed()) {
      topdown.world = worldFrom(world, model_paths, seed);
      return tools::topDownTool(topdown, std::cout, std::cerr);
    }
    return runSimulation(options);
  } catch (const std::exception& e) {
    std::cerr << "world_sim: " << e.what() << "\n";
    return 1;
  }
}
