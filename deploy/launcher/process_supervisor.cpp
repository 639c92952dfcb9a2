#include "deploy/launcher/process_supervisor.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <stdexcept>

namespace murmur::launch {

std::string ProcessExit::describe() const {
  if (signal != 0) return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exited with status " + std::to_string(exit_code);
}

ProcessSupervisor::~ProcessSupervisor() {
  for (Child& c : children_) {
    if (!c.exit && c.pid > 0) {
      kill(c.pid, SIGKILL);
      waitpid(c.pid, nullptr, 0);
    }
    if (c.out_fd >= 0) close(c.out_fd);
    if (c.log_fd >= 0) close(c.log_fd);
  }
}

std::size_t ProcessSupervisor::start(const ProcessSpec& spec) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  const int log_fd = spec.log_path.empty() ? -1 : open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (!spec.log_path.empty() && log_fd < 0) throw std::runtime_error("cannot write " + spec.log_path);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGPIPE, SIG_DFL);
    std::vector<char*> argv;
    for (const std::string& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    const std::string msg = "cannot execute " + spec.argv[0] + ": " + std::strerror(errno) + "\n";
    (void)!write(STDERR_FILENO, msg.data(), msg.size());
    _exit(127);
  }
  close(fds[1]);
  fcntl(fds[0], F_SETFL, fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  Child child;
  child.spec = spec;
  child.pid = pid;
  child.out_fd = fds[0];
  child.log_fd = log_fd;
  children_.push_back(std::move(child));
  return children_.size() - 1;
}

void ProcessSupervisor::emitLine(Child& child, const std::string& line) {
  const std::string prefixed = "[" + child.spec.name + "] " + line + "\n";
  std::cout << prefixed << std::flush;
  if (child.log_fd >= 0) (void)!write(child.log_fd, (line + "\n").data(), line.size() + 1);
}

void ProcessSupervisor::copyOutput(Child& child, bool flush_partial) {
  char buffer[8192];
  for (;;) {
    const ssize_t n = read(child.out_fd, buffer, sizeof buffer);
    if (n <= 0) break;
    child.pending.append(buffer, static_cast<std::size_t>(n));
    std::size_t start = 0;
    for (std::size_t nl; (nl = child.pending.find('\n', start)) != std::string::npos; start = nl + 1)
      emitLine(child, child.pending.substr(start, nl - start));
    child.pending.erase(0, start);
  }
  if (flush_partial && !child.pending.empty()) {
    emitLine(child, child.pending);
    child.pending.clear();
  }
}

void ProcessSupervisor::pump(int timeout_ms, const std::function<void(const Child&)>& on_exit) {
  std::vector<pollfd> fds;
  for (const Child& c : children_)
    if (c.out_fd >= 0) fds.push_back({c.out_fd, POLLIN, 0});
  if (!fds.empty()) poll(fds.data(), fds.size(), timeout_ms);
  for (Child& c : children_) {
    if (c.out_fd < 0) continue;
    copyOutput(c, false);
    if (c.exit) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
      ProcessExit e;
      if (WIFEXITED(status)) e.exit_code = WEXITSTATUS(status);
      if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
      c.exit = e;
      copyOutput(c, true);
      close(c.out_fd);
      c.out_fd = -1;
      on_exit(c);
    }
  }
}

void ProcessSupervisor::signalAll(int sig) {
  for (const Child& c : children_)
    if (!c.exit) kill(c.pid, sig);
}

void ProcessSupervisor::signalRole(const std::string& role, int sig) {
  for (const Child& c : children_)
    if (!c.exit && c.spec.role == role) kill(c.pid, sig);
}

bool ProcessSupervisor::anyRunning() const {
  for (const Child& c : children_)
    if (!c.exit) return true;
  return false;
}

bool ProcessSupervisor::roleRunning(const std::string& role) const {
  for (const Child& c : children_)
    if (!c.exit && c.spec.role == role) return true;
  return false;
}

}  // namespace murmur::launch
