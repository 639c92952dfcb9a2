#include <gtest/gtest.h>

#include "common/config/scenario_document.h"
#include "common/dds/dds_config.h"
#include "world_sim/app/world_sim_config.h"

namespace murmur::config {
namespace {

using world_sim::WorldSimConfig;

std::string errorOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    WorldSimConfig config;
    ScenarioDocument::parse(yaml, overrides).read(config);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsValidate) {
  WorldSimConfig config;
  EXPECT_NO_THROW(ScenarioDocument::parse("{}").read(config));
  EXPECT_EQ(config.common.team.robots, 3);
  EXPECT_EQ(config.common.clock.mode, ClockMode::kLockstep);
}

TEST(Config, ShippedDefaultScenarioValidates) {
  WorldSimConfig config;
  EXPECT_NO_THROW(ScenarioDocument::loadFile(MURMUR_SOURCE_DIR "/deploy/scenarios/default.yaml").read(config));
}

TEST(Config, UnknownKeyNamesItsFullPath) {
  const std::string error = errorOf("clock:\n  tick_periodd_s: 0.1\n");
  EXPECT_NE(error.find("clock.tick_periodd_s: unknown key"), std::string::npos) << error;
  EXPECT_NE(error.find("tick_period_s"), std::string::npos) << "lists the known keys: " << error;
}

TEST(Config, UnknownTopLevelSectionIsRejected) {
  const std::string error = errorOf("wrold: {}\n");
  EXPECT_NE(error.find("wrold: unknown section (known sections: "), std::string::npos) << error;
  EXPECT_NE(error.find("world"), std::string::npos) << "suggests the real sections: " << error;
}

TEST(Config, SectionsOwnedByOtherProcessesAreLeftToThem) {
  EXPECT_EQ(errorOf("mapping:\n  anything: 1\nplanning: {}\n"), "");
}

/// Two keys of a section world_sim owns, as another process reads them.
struct PartOfClock {
  static constexpr bool kPartOfSection = true;
  double tick_period_s = 0.0;
  template <class V>
  void visitFields(V& v) {
    v("tick_period_s", tick_period_s);
  }
};
struct ReadsPartOfClock {
  PartOfClock clock;
  template <class V>
  void visitFields(V& v) {
    v("clock", clock);
  }
};

TEST(Config, PartOfASectionReadsItsKeysAndLeavesTheRestToTheOwner) {
  ReadsPartOfClock config;
  ScenarioDocument::parse("clock:\n  tick_period_s: 0.05\n  mode: free_run\n  no_such_key: 1\n").read(config);
  EXPECT_DOUBLE_EQ(config.clock.tick_period_s, 0.05);
  // Its own keys are still checked.
  try {
    ScenarioDocument::parse("clock:\n  tick_period_s: fast\n").read(config);
    ADD_FAILURE() << "a bad value of a key it reads must be reported";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("clock.tick_period_s: expected a number"), std::string::npos) << e.what();
  }
  // The owner still rejects the unknown key.
  EXPECT_NE(errorOf("clock:\n  no_such_key: 1\n").find("clock.no_such_key: unknown key"), std::string::npos);
}

TEST(Config, WrongTypeNamesTheKeyAndTheValue) {
  const std::string error = errorOf("dds:\n  team:\n    flow_period_ms: fast\n");
  EXPECT_NE(error.find("dds.team.flow_period_ms: expected an integer, got 'fast'"), std::string::npos) << error;
}

TEST(Config, OutOfRangeValueNamesTheKeyAndTheReason) {
  const std::string error = errorOf("clock:\n  tick_period_s: -0.5\n");
  EXPECT_NE(error.find("clock.tick_period_s: must be in (0, 10]"), std::string::npos) << error;
}

TEST(Config, NestedValidationNamesTheListIndex) {
  const std::string error = errorOf("dds:\n  team:\n    interfaces: [127.0.0.1, not-an-ip]\n");
  EXPECT_NE(error.find("dds.team.interfaces[1]: not an IPv4 address"), std::string::npos) << error;
}

TEST(Config, BadEnumListsTheValidSpellings) {
  const std::string error = errorOf("clock:\n  mode: turbo\n");
  EXPECT_NE(error.find("clock.mode: expected one of lockstep, free_running, got 'turbo'"), std::string::npos) << error;
}

TEST(Config, AllProblemsAreReportedAtOnce) {
  const std::string error = errorOf("duration_s: 0\nteam:\n  robots: 0\nbogus: 1\n");
  EXPECT_NE(error.find("3 problems"), std::string::npos) << error;
}

TEST(Config, OverridesApplyAfterTheFileAndAreChecked) {
  WorldSimConfig config;
  ScenarioDocument::parse("team:\n  robots: 2\n", {"team.robots=5", "clock.tick_period_s=0.05"}).read(config);
  EXPECT_EQ(config.common.team.robots, 5);
  EXPECT_DOUBLE_EQ(config.common.clock.tick_period_s, 0.05);
  EXPECT_NE(errorOf("{}", {"team.robots=many"}).find("team.robots: expected an integer"), std::string::npos);
  EXPECT_THROW(ScenarioDocument::parse("{}", {"no_equals_sign"}), ConfigError);
}

TEST(Config, YamlSyntaxErrorGivesTheLine) {
  try {
    ScenarioDocument::parse("team:\n  robots: [1,\n");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("line"), std::string::npos) << e.what();
  }
}

TEST(Config, APathMayStartWithAnEnvironmentVariable) {
  const ScenarioDocument doc = ScenarioDocument::parse("base_dir: /scenarios\n");
  ::setenv("MURMUR_TEST_WORLDS", "/data/worlds", 1);
  EXPECT_EQ(doc.resolvePath("${MURMUR_TEST_WORLDS}/office/office.dae"), "/data/worlds/office/office.dae");
  ::setenv("MURMUR_TEST_WORLDS", "relative/worlds", 1);  // a relative value is taken from the scenario's folder
  EXPECT_EQ(doc.resolvePath("${MURMUR_TEST_WORLDS}/a.dae"), "/scenarios/relative/worlds/a.dae");
  ::unsetenv("MURMUR_TEST_WORLDS");
  try {
    doc.resolvePath("${MURMUR_TEST_WORLDS}/a.dae");
    FAIL() << "an unset variable must be an error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("MURMUR_TEST_WORLDS"), std::string::npos) << e.what();
  }
  EXPECT_THROW(doc.resolvePath("${MURMUR_TEST_WORLDS/a.dae"), ConfigError);
  EXPECT_EQ(doc.resolvePath("worlds/a.dae"), "/scenarios/worlds/a.dae");
  EXPECT_EQ(doc.resolvePath("/abs/a.dae"), "/abs/a.dae");
}

TEST(Config, MissingFileIsNamed) {
  try {
    ScenarioDocument::loadFile("/nonexistent/scenario.yaml");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.yaml"), std::string::npos);
  }
}

TEST(Config, EffectiveConfigReadsBackToTheSameValues) {
  WorldSimConfig original;
  ScenarioDocument::parse("team: {robots: 7}\nclock: {mode: free_running, real_time_factor: 2.5}\n").read(original);
  WorldSimConfig again;
  ScenarioDocument::parse(ScenarioDocument::effective(original)).read(again);
  EXPECT_EQ(again.common.team.robots, 7);
  EXPECT_EQ(again.common.clock.mode, ClockMode::kFreeRunning);
  EXPECT_DOUBLE_EQ(again.common.clock.real_time_factor, 2.5);
  EXPECT_EQ(again.dds.team.interfaces, original.dds.team.interfaces);
}

}  // namespace
}  // namespace murmur::config
