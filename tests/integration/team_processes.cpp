#include "tests/integration/team_processes.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "robot_agent/mapping/gmm/gmm_file.h"

namespace murmur::testing {

TeamProcesses::TeamProcesses(std::string scenario, std::string run_dir, std::vector<std::string> overrides)
    : scenario_(std::move(scenario)), run_dir_(std::move(run_dir)), overrides_(std::move(overrides)) {
  std::filesystem::create_directories(run_dir_ + "/logs");
}

TeamProcesses::~TeamProcesses() {
  for (const auto& [name, pid] : running_) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
}

pid_t TeamProcesses::start(const std::string& name, const std::string& exe, const std::vector<std::string>& extra,
                           const std::vector<std::string>& wrapper) {
  std::vector<std::string> args = wrapper;
  args.insert(args.end(), {std::string(MURMUR_BINARY_DIR) + "/bin/" + exe, "--scenario", scenario_, "--run-dir", run_dir_});
  for (const std::string& o : overrides_) args.insert(args.end(), {"--set", o});
  args.insert(args.end(), extra.begin(), extra.end());
  const std::string log_path = run_dir_ + "/logs/" + name + ".log";
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  running_[name] = pid;
  if (std::find(names_.begin(), names_.end(), name) == names_.end()) names_.push_back(name);
  return pid;
}

bool TeamProcesses::signal(const std::string& name, int sig) {
  auto it = running_.find(name);
  return it != running_.end() && kill(it->second, sig) == 0;
}

int TeamProcesses::wait(const std::string& name, double timeout_s) {
  auto it = running_.find(name);
  if (it == running_.end()) return -1000;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (waitpid(it->second, &status, WNOHANG) == it->second) {
      running_.erase(it);
      return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return -1000;
}

std::string TeamProcesses::log(const std::string& name) const {
  std::ifstream in(run_dir_ + "/logs/" + name + ".log");
  std::stringstream text;
  if (in) text << in.rdbuf();
  return text.str();
}

bool TeamProcesses::waitForLog(const std::string& name, const std::string& text, double timeout_s) const {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (log(name).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

std::string TeamProcesses::logs() const {
  std::string out;
  for (const std::string& name : names_) {
    const std::string all = log(name);
    out += "--- " + name + " ---\n" + (all.size() > 4000 ? all.substr(all.size() - 4000) : all) + "\n";
  }
  return out;
}

MapDump readMapDump(const std::string& path) {
  MapDump dump;
  mapping::GmmStore store;
  const mapping::GmmFile::Result r = mapping::GmmFile::load(path, store);
  dump.ok = r.ok;
  dump.message = r.message;
  for (const mapping::GmmStore::Entry* e : store.all()) {
    dump.digest.add(e->component);
    dump.components.push_back(e->component);
  }
  std::sort(dump.components.begin(), dump.components.end(),
            [](const mapping::GaussianComponent& a, const mapping::GaussianComponent& b) { return a.id < b.id; });
  for (const mapping::GaussianComponent& c : dump.components) dump.ids.push_back(c.id);
  return dump;
}

void expectConverged(const std::string& run_dir, int robots, const std::string& logs) {
  std::vector<MapDump> dumps;
  for (int r = 1; r <= robots; ++r) {
    dumps.push_back(readMapDump(run_dir + "/maps/robot_" + std::to_string(r) + ".gmm"));
    ASSERT_TRUE(dumps.back().ok) << dumps.back().message << "\n" << logs;
  }
  std::set<std::uint64_t> created;  // the union of what each robot holds of its own
  for (int r = 1; r <= robots; ++r) {
    std::size_t own = 0;
    for (const mapping::ComponentId id : dumps[static_cast<std::size_t>(r - 1)].ids)
      if (id.robot() == r) {
        created.insert(id.value);
        ++own;
      }
    EXPECT_GT(own, 0U) << "robot " << r << " mapped nothing\n" << logs;
  }
  for (int r = 1; r <= robots; ++r) {
    const MapDump& d = dumps[static_cast<std::size_t>(r - 1)];
    EXPECT_EQ(d.ids.size(), created.size()) << "robot " << r << "\n" << logs;
    EXPECT_TRUE(d.digest == dumps[0].digest) << "robot " << r << " differs from robot 1 (" << d.digest.count() << " vs "
                                             << dumps[0].digest.count() << " components)\n" << logs;
  }
}

}  // namespace murmur::testing
