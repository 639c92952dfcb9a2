// Every murmur executable answers --version with one line naming itself, the project's version
// and the commit the binaries were built from; all of them name the same build, and outside a
// checkout with uncommitted changes the commit is the source tree's HEAD.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <regex>
#include <string>

#include "common/util/build_info.h"

namespace murmur {
namespace {

/// stdout of `command` and its exit status.
std::pair<std::string, int> capture(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return {"", -1};
  std::array<char, 256> buffer{};
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) out += buffer.data();
  const int status = ::pclose(pipe);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

TEST(VersionFlags, EveryProgramNamesItselfTheVersionAndOneCommit) {
  const std::regex line(R"(^([a-z_]+) ([0-9]+\.[0-9]+\.[0-9]+) \(commit ([0-9a-f]{12}(-dirty)?|unknown)\)\n$)");
  for (const char* program : {"murmur_launch", "robot_agent", "world_sim", "monitor", "murmur_netns", "murmur_link_delayer",
                              "map_safety", "solo_explore"}) {
    const auto [out, status] = capture(std::string(MURMUR_BINARY_DIR) + "/bin/" + program + " --version");
    EXPECT_EQ(status, 0) << program;
    std::smatch m;
    ASSERT_TRUE(std::regex_match(out, m, line)) << program << ": " << out;
    EXPECT_EQ(m[1].str(), program);
    EXPECT_EQ(m[2].str(), util::buildVersion()) << program;
    EXPECT_EQ(m[3].str(), util::buildCommit()) << program << " was built from another commit than this test";
  }
}

TEST(VersionFlags, TheCommitIsTheSourceTreesHead) {
  const auto [head, status] = capture("git -C '" MURMUR_SOURCE_DIR "' rev-parse --short=12 HEAD 2>/dev/null");
  if (status != 0 || head.empty()) GTEST_SKIP() << "the sources are not a git checkout";
  const std::string commit = util::buildCommit();
  // A commit made after the last build leaves the binaries one commit behind: rebuild to compare.
  EXPECT_EQ(commit.substr(0, 12), head.substr(0, 12)) << "rebuild after committing";
}

}  // namespace
}  // namespace murmur
