#include "monitor/dashboard/headless_browser.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace murmur::monitor {

std::optional<std::string> HeadlessBrowser::find() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  std::vector<std::string> folders;
  while (std::getline(dirs, dir, ':')) folders.push_back(dir);
  for (const char* name : {"chromium", "chromium-browser"})
    for (const std::string& d : folders) {
      const std::string candidate = d + "/" + name;
      if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
  return std::nullopt;
}

HeadlessBrowser::HeadlessBrowser(std::string browser, std::string profile_dir)
    : browser_(std::move(browser)), profile_dir_(std::move(profile_dir)) {}

BrowserRun HeadlessBrowser::dumpDom(const std::string& url, int script_time_ms, double timeout_s, int width, int height) const {
  return run({"--virtual-time-budget=" + std::to_string(script_time_ms), "--hide-scrollbars",
              "--window-size=" + std::to_string(width) + "," + std::to_string(height), "--dump-dom", url},
             timeout_s);
}

BrowserRun HeadlessBrowser::screenshot(const std::string& url, const std::string& png_path, int script_time_ms,
                                       double timeout_s, int width, int height) const {
  return run({"--virtual-time-budget=" + std::to_string(script_time_ms), "--hide-scrollbars",
              "--window-size=" + std::to_string(width) + "," + std::to_string(height), "--screenshot=" + png_path, url},
             timeout_s);
}

BrowserRun HeadlessBrowser::run(std::vector<std::string> extra, double timeout_s) const {
  BrowserRun result;
  std::error_code ec;
  std::filesystem::create_directories(profile_dir_, ec);
  std::vector<std::string> args = {browser_, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                                   "--disable-extensions", "--disable-dev-shm-usage", "--user-data-dir=" + profile_dir_};
  for (std::string& a : extra) args.push_back(std::move(a));
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int out[2];
  if (::pipe(out) != 0) return result;
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(out[0]);
    ::close(out[1]);
    return result;
  }
  if (pid == 0) {
    ::setpgid(0, 0);  // its own group: the renderer and GPU children die with it
    ::dup2(out[1], STDOUT_FILENO);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDERR_FILENO);
    ::close(out[0]);
    ::close(out[1]);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out[1]);
  result.started = true;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  char buffer[65536];
  bool open = true;
  while (open) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      result.timed_out = true;
      ::kill(-pid, SIGKILL);
      break;
    }
    pollfd p{out[0], POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(std::min<long long>(left, 200))) <= 0) continue;
    const ssize_t n = ::read(out[0], buffer, sizeof buffer);
    if (n <= 0) open = false;
    else result.output.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(out[0]);
  int status = 0;
  if (!result.timed_out) {
    // stdout closed: the browser is exiting; give it a moment, then make sure.
    for (int i = 0; i < 50 && ::waitpid(pid, &status, WNOHANG) == 0; ++i) ::usleep(100000);
    if (::waitpid(pid, &status, WNOHANG) == 0) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
    }
  } else {
    ::waitpid(pid, &status, 0);
  }
  ::kill(-pid, SIGKILL);  // leftover helper processes of the group
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  return result;
}

}  // namespace murmur::monitor
