#include "deploy/launcher/process_supervisor.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace murmur::launch {

namespace {

constexpr const char* kClear = "\x1b[J";  // the live view's "clear to the end of the screen"

bool mentions(const std::string& line, const char* word) {
  const std::size_t n = std::strlen(word);
  for (std::size_t i = 0; i + n <= line.size(); ++i)
    if (std::equal(word, word + n, line.begin() + static_cast<std::ptrdiff_t>(i),
                   [](char a, char b) { return a == std::tolower(static_cast<unsigned char>(b)); }))
      return true;
  return false;
}

void makePipe(int fds[2]) {
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
}

}  // namespace

bool isLoggerLine(const std::string& line) {
  // "%H:%M:%S.%e L [tag] " (common/logging): 12 characters of time, a space, the level letter.
  return line.size() >= 15 && std::isdigit(static_cast<unsigned char>(line[0])) && line[2] == ':' && line[5] == ':' &&
         line[8] == '.' && line[12] == ' ' && line[14] == ' ';
}

bool isNotableLine(const std::string& line) {
  if (isLoggerLine(line)) return line[13] == 'W' || line[13] == 'E' || line[13] == 'C';
  return mentions(line, "error") || mentions(line, "warn") || mentions(line, "cannot");
}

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
    if (c.view_fd >= 0) close(c.view_fd);
    if (c.log_fd >= 0) close(c.log_fd);
  }
}

std::size_t ProcessSupervisor::start(const ProcessSpec& spec) {
  const bool split = mode_ == ConsoleMode::kLiveView && spec.live_view;
  int fds[2];
  int view[2] = {-1, -1};
  makePipe(fds);
  if (split) makePipe(view);
  const int log_fd = spec.log_path.empty() ? -1 : open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (!spec.log_path.empty() && log_fd < 0) throw std::runtime_error("cannot write " + spec.log_path);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    dup2(split ? view[1] : fds[1], STDOUT_FILENO);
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
  if (split) {
    close(view[1]);
    fcntl(view[0], F_SETFL, fcntl(view[0], F_GETFL) | O_NONBLOCK);
    child.view_fd = view[0];
    view_open_ = true;
  }
  children_.push_back(std::move(child));
  return children_.size() - 1;
}

void ProcessSupervisor::writeOut(const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(STDOUT_FILENO, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // a closed terminal must not stop the run
    done += static_cast<std::size_t>(n);
  }
}

void ProcessSupervisor::showAboveTable(const std::string& text) {
  if (mode_ == ConsoleMode::kLines) {
    writeOut(text);
    return;
  }
  held_ += text;
  flushHeld();
}

void ProcessSupervisor::flushHeld() {
  if (held_.empty()) return;
  const auto lines = std::count(frame_.begin(), frame_.end(), '\n');
  if (!view_open_ || lines == 0) {
    writeOut(held_);
    held_.clear();
    return;
  }
  // Only between two drawings (the table complete): wipe it, print, draw it again below. The
  // live view's next redraw moves up over exactly these lines.
  if (frame_.back() != '\n' || frame_.find('\x1b') != std::string::npos) return;
  writeOut("\x1b[" + std::to_string(lines) + "F" + kClear + held_ + frame_);
  held_.clear();
}

void ProcessSupervisor::announce(const std::string& line) { showAboveTable(line + "\n"); }

void ProcessSupervisor::emitLine(Child& child, const std::string& line) {
  if (child.log_fd >= 0) (void)!write(child.log_fd, (line + "\n").data(), line.size() + 1);
  // A multi-line "effective configuration:" message stays in the log (hundreds of lines).
  if (child.in_config_block && !isLoggerLine(line)) return;
  child.in_config_block = isLoggerLine(line) && line.size() >= 24 && line.compare(line.size() - 24, 24, "effective configuration:") == 0;
  if (child.in_config_block) return;
  const bool notable = isNotableLine(line);
  if (notable) ++notable_lines_;
  if (mode_ == ConsoleMode::kLogOnly || (mode_ == ConsoleMode::kLiveView && !notable)) return;
  showAboveTable("[" + child.spec.name + "] " + line + "\n");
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

void ProcessSupervisor::copyView(Child& child) {
  char buffer[8192];
  for (;;) {
    const ssize_t n = read(child.view_fd, buffer, sizeof buffer);
    if (n <= 0) break;
    const std::string chunk(buffer, static_cast<std::size_t>(n));
    writeOut(chunk);
    frame_ += chunk;
    const std::size_t clear = frame_.rfind(kClear);
    if (clear != std::string::npos) frame_.erase(0, clear + std::strlen(kClear));
  }
  flushHeld();
}

void ProcessSupervisor::pump(int timeout_ms, const std::function<void(const Child&)>& on_exit) {
  std::vector<pollfd> fds;
  for (const Child& c : children_) {
    if (c.out_fd >= 0) fds.push_back({c.out_fd, POLLIN, 0});
    if (c.view_fd >= 0) fds.push_back({c.view_fd, POLLIN, 0});
  }
  if (!fds.empty()) poll(fds.data(), fds.size(), timeout_ms);
  for (Child& c : children_) {
    if (c.view_fd >= 0) copyView(c);
    if (c.out_fd < 0) continue;
    copyOutput(c, false);
    if (c.exit) continue;
    int status = 0;
    rusage usage{};
    if (wait4(c.pid, &status, WNOHANG, &usage) == c.pid) {
      ProcessExit e;
      if (WIFEXITED(status)) e.exit_code = WEXITSTATUS(status);
      if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
      e.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
      c.exit = e;
      if (c.view_fd >= 0) {
        copyView(c);
        close(c.view_fd);
        c.view_fd = -1;
        // The last table stays on the screen; what follows is printed below it.
        view_open_ = false;
        frame_.clear();
        flushHeld();
      }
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
