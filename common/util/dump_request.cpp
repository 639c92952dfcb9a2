#include "common/util/dump_request.h"

#include <atomic>
#include <csignal>

namespace murmur::util {
namespace {

std::atomic<bool> g_requested{false};

extern "C" void onUsr1(int) { g_requested.store(true); }

}  // namespace

void DumpRequest::install() {
  struct sigaction action {};
  action.sa_handler = onUsr1;
  sigemptyset(&action.sa_mask);
  sigaction(SIGUSR1, &action, nullptr);
}

bool DumpRequest::take() { return g_requested.exchange(false); }

}  // namespace murmur::util
