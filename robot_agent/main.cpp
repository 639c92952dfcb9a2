#include <iostream>

#include <CLI/CLI.hpp>

#include "common/cli/process_options.h"
#include "common/dds/dds_node.h"
#include "common/logging/logging.h"
#include "common/util/shutdown.h"
#include "robot_agent/app/incarnation_store.h"
#include "robot_agent/app/robot_agent_app.h"
#include "common/util/build_info.h"

int main(int argc, char** argv) {
  using namespace murmur;
  CLI::App app{"robot_agent: one robot of the team (mapping, view library, planner)"};
  app.set_version_flag("--version", util::versionLine("robot_agent"));
  cli::ProcessOptions options;
  int robot = 0;
  cli::addProcessOptions(app, options);
  app.add_option("--id", robot, "Robot id, 1..team.robots")->required()->check(CLI::Range(1, 65535));
  CLI11_PARSE(app, argc, argv);
  try {
    robot_agent::RobotAgentConfig config;
    cli::loadScenario(options).read(config);
    if (robot > config.common.team.robots)
      throw config::ConfigError("--id " + std::to_string(robot) + " is outside the team (team.robots = " +
                                std::to_string(config.common.team.robots) + ")");
    if (options.check_only) {
      std::cout << config::ScenarioDocument::effective(config) << "\n";
      return 0;
    }
    const std::string tag = "robot " + std::to_string(robot);
    auto log = logging::makeProcessLogger("robot_agent", tag, options.log_level);
    // Security events (refused participants, Fast DDS's deduplicated security messages) into our log:
    // a refusal is the defence working, so a warning, which the launcher also shows above its table.
    murmur::dds::setSecurityLogSink([log](const std::string& line) { log->warn("{}", line); });
    util::Shutdown::installSignalHandlers();
    std::string state_dir = config.robot.state_dir;
    if (state_dir.empty()) state_dir = options.run_dir.empty() ? "murmur_state" : options.run_dir + "/state";
    const std::uint16_t incarnation = robot_agent::IncarnationStore(state_dir, robot).next();
    log->info("effective configuration:\n{}", config::ScenarioDocument::effective(config));
    {
      robot_agent::RobotAgentApp agent(config, static_cast<std::uint16_t>(robot), incarnation, options.run_dir, log);
      agent.run();
    }
    murmur::dds::setSecurityLogSink({});  // the participants are gone with the app
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "robot_agent: " << e.what() << "\n";
    return 1;
  }
}
