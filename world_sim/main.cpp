#include <iostream>

#include <CLI/CLI.hpp>

#include "common/cli/process_options.h"
#include "common/logging/logging.h"
#include "common/util/shutdown.h"
#include "world_sim/app/world_sim_app.h"

int main(int argc, char** argv) {
  using namespace murmur;
  CLI::App app{"world_sim: the simulated world (clock, depth cameras, robot motion)"};
  cli::ProcessOptions options;
  cli::addProcessOptions(app, options);
  CLI11_PARSE(app, argc, argv);
  try {
    world_sim::WorldSimConfig config;
    cli::loadScenario(options).read(config);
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
  } catch (const std::exception& e) {
    std::cerr << "world_sim: " << e.what() << "\n";
    return 1;
  }
}
