#include "common/util/shutdown.h"

#include <csignal>
#include <thread>

namespace murmur::util {
namespace {

std::atomic<bool> g_requested{false};
std::atomic<int> g_signal{0};

extern "C" void onSignal(int sig) {
  g_signal.store(sig);
  g_requested.store(true);
}

}  // namespace

void Shutdown::installSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool Shutdown::requested() { return g_requested.load(); }
void Shutdown::request() { g_requested.store(true); }
int Shutdown::signal() { return g_signal.load(); }

bool Shutdown::sleepFor(std::chrono::milliseconds duration) {
  const auto end = std::chrono::steady_clock::now() + duration;
  while (std::chrono::steady_clock::now() < end) {
    if (requested()) return true;
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(std::chrono::milliseconds(20), end - std::chrono::steady_clock::now()));
  }
  return requested();
}

}  // namespace murmur::util
