#include "tests/network/netns_probe.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <cstring>
#include <thread>

#include "deploy/netns/netns_host.h"

namespace murmur::testing {
namespace {

double steadyNow() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// CLOCK_REALTIME seconds: the clock of the kernel's receive timestamps.
double realNow() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

}  // namespace

int udpSocketIn(const std::string& ns, const std::string& address, int port) {
  const int target = open(("/run/netns/" + ns).c_str(), O_RDONLY | O_CLOEXEC);
  const int home = open("/proc/thread-self/ns/net", O_RDONLY | O_CLOEXEC);
  if (target < 0 || home < 0 || setns(target, CLONE_NEWNET) != 0) {
    if (target >= 0) close(target);
    if (home >= 0) close(home);
    return -1;
  }
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  setns(home, CLONE_NEWNET);
  close(target);
  close(home);
  if (fd < 0) return -1;
  const int buffer = 8 << 20;
  setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &buffer, sizeof buffer);
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  inet_pton(AF_INET, address.c_str(), &addr.sin_addr);
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

StreamResult runStream(int tx, int rx, const std::string& address, int port, int count, int payload_bytes, int interval_us, double drain_s) {
  StreamResult result;
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  inet_pton(AF_INET, address.c_str(), &to.sin_addr);
  std::atomic<bool> all_sent{false};
  std::thread receiver([&] {
    std::vector<char> buffer(65536);
    double quiet_since = 0.0;
    for (;;) {
      pollfd p{rx, POLLIN, 0};
      if (poll(&p, 1, 20) == 1) {
        // The kernel's arrival stamp: a test thread woken late must not look like delay.
        iovec io{buffer.data(), buffer.size()};
        alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
        msghdr msg{};
        msg.msg_iov = &io;
        msg.msg_iovlen = 1;
        msg.msg_control = control;
        msg.msg_controllen = sizeof control;
        const ssize_t n = recvmsg(rx, &msg, 0);
        if (n < static_cast<ssize_t>(sizeof(double))) continue;
        double now = realNow();
        for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c))
          if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
            timespec ts{};
            std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
            now = static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
          }
        double sent_at = 0.0;
        std::memcpy(&sent_at, buffer.data(), sizeof sent_at);
        if (result.received == 0) result.first_rx_s = now;
        result.last_rx_s = now;
        ++result.received;
        result.received_bytes += static_cast<std::uint64_t>(n);
        result.latency_ms.push_back((now - sent_at) * 1000.0);
      }
      if (quiet_since > 0.0 && steadyNow() - quiet_since > drain_s) break;
      if (quiet_since == 0.0 && all_sent.load()) quiet_since = steadyNow();
    }
  });
  std::vector<char> payload(static_cast<std::size_t>(payload_bytes), 'x');
  const double start = steadyNow();
  for (int i = 0; i < count; ++i) {
    const double due = start + i * interval_us * 1e-6;
    while (steadyNow() < due) std::this_thread::sleep_for(std::chrono::microseconds(50));
    const double now = realNow();
    std::memcpy(payload.data(), &now, sizeof now);
    sendto(tx, payload.data(), payload.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  }
  all_sent = true;
  receiver.join();
  result.sent = count;
  return result;
}

std::optional<std::string> netnsUnavailable() { return netns::NetnsHost::unavailableReason(); }

std::string testPrefix() { return "mmt" + std::to_string(getpid() % 1000000); }

}  // namespace murmur::testing
