#include <iostream>

#include <CLI/CLI.hpp>

#include "common/cli/process_options.h"
#include "common/dds/dds_node.h"
#include "common/logging/logging.h"
#include "common/util/shutdown.h"
#include "monitor/app/monitor_app.h"
#include "common/util/build_info.h"

int main(int argc, char** argv) {
  using namespace murmur;
  CLI::App app{"monitor: passive ground station measuring team traffic and exploration progress"};
  app.set_version_flag("--version", util::versionLine("monitor"));
  cli::ProcessOptions options;
  cli::addProcessOptions(app, options);
  CLI11_PARSE(app, argc, argv);
  try {
    monitor::MonitorConfig config;
    const config::ScenarioDocument scenario = cli::loadScenario(options);
    scenario.read(config);
    config.world = config.world.resolved([&](const std::string& p) { return scenario.resolvePath(p); });
    if (options.check_only) {
      std::cout << config::ScenarioDocument::effective(config) << "\n";
      return 0;
    }
    auto log = logging::makeProcessLogger("monitor", "monitor", options.log_level);
    // Security events (refused participants, Fast DDS's deduplicated security messages) into our log:
    // a refusal is the defence working, so a warning, which the launcher also shows above its table.
    murmur::dds::setSecurityLogSink([log](const std::string& line) { log->warn("{}", line); });
    log->info("effective configuration:\n{}", config::ScenarioDocument::effective(config));
    util::Shutdown::installSignalHandlers();
    {
      monitor::MonitorApp monitor(config, options.run_dir, log);
      monitor.run();  // writes monitor.json and the other outputs into the run folder
    }
    murmur::dds::setSecurityLogSink({});  // the participants are gone with the app
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "monitor: " << e.what() << "\n";
    return 1;
  }
}
