// murmur_link_delayer: the user-space delay for kernels without sch_netem (docs/network.md).
// Runs inside a robot's namespace, owns the tap that carries the robot's TEAM address and
// forwards its frames to the veth end on the TEAM bridge after delay +- jitter; frames from
// the bridge go to the tap at once. Prints "ready" when both ends are open.
#include <fcntl.h>
#include <linux/if_packet.h>
#include <linux/if_tun.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <arpa/inet.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "deploy/netns/delay_line.h"
#include "deploy/netns/frame_checksum.h"
#include "common/util/build_info.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int openTap(const std::string& name) {
  const int fd = open("/dev/net/tun", O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return -1;
  ifreq req{};
  req.ifr_flags = IFF_TAP | IFF_NO_PI;
  std::strncpy(req.ifr_name, name.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd, TUNSETIFF, &req) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

int openWire(const std::string& name) {
  const int fd = socket(AF_PACKET, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, htons(ETH_P_ALL));
  if (fd < 0) return -1;
  const int one = 1;
  // Our own transmissions must not come back as receptions.
  setsockopt(fd, SOL_PACKET, PACKET_IGNORE_OUTGOING, &one, sizeof one);
  // Tells which frames carry only a partial (offloaded) checksum.
  setsockopt(fd, SOL_PACKET, PACKET_AUXDATA, &one, sizeof one);
  sockaddr_ll addr{};
  addr.sll_family = AF_PACKET;
  addr.sll_protocol = htons(ETH_P_ALL);
  addr.sll_ifindex = static_cast<int>(if_nametoindex(name.c_str()));
  if (addr.sll_ifindex == 0 || bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

/// One frame from the packet socket, its checksum completed when the sender offloaded it.
ssize_t receiveFrame(int fd, std::vector<std::uint8_t>& buffer) {
  iovec io{buffer.data(), buffer.size()};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(tpacket_auxdata))];
  msghdr msg{};
  msg.msg_iov = &io;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = recvmsg(fd, &msg, 0);
  if (n <= 0) return n;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_PACKET || c->cmsg_type != PACKET_AUXDATA) continue;
    tpacket_auxdata aux;
    std::memcpy(&aux, CMSG_DATA(c), sizeof aux);
    if (aux.tp_status & TP_STATUS_CSUMNOTREADY) murmur::netns::completeL4Checksum(buffer.data(), static_cast<std::size_t>(n));
  }
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"murmur_link_delayer: delays the frames a tap sends by delay +- jitter on their way to a veth"};
  app.set_version_flag("--version", murmur::util::versionLine("murmur_link_delayer"));
  std::string tap_name, wire_name;
  murmur::netns::DelayLine::Config config;
  app.add_option("--tap", tap_name, "Existing tap device (carries the robot's address)")->required();
  app.add_option("--wire", wire_name, "Veth end towards the bridge")->required();
  app.add_option("--delay-ms", config.delay_ms, "Mean one-way delay")->check(CLI::Range(0.0, 10000.0));
  app.add_option("--jitter-ms", config.jitter_ms, "Uniform spread: delay +- jitter")->check(CLI::Range(0.0, 10000.0));
  app.add_option("--seed", config.seed, "Jitter seed");
  CLI11_PARSE(app, argc, argv);
  murmur::config::Issues issues;
  config.validate(issues);
  if (!issues.empty()) {
    std::cerr << "murmur_link_delayer: " << issues.all().front().key << ": " << issues.all().front().reason << "\n";
    return 2;
  }
  const int tap = openTap(tap_name);
  if (tap < 0) {
    std::cerr << "murmur_link_delayer: cannot attach to tap " << tap_name << ": " << std::strerror(errno) << "\n";
    return 1;
  }
  const int wire = openWire(wire_name);
  if (wire < 0) {
    std::cerr << "murmur_link_delayer: cannot open a packet socket on " << wire_name << ": " << std::strerror(errno) << "\n";
    return 1;
  }
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  std::signal(SIGPIPE, SIG_IGN);
  std::cout << "ready" << std::endl;

  murmur::netns::DelayLine line(config);
  std::vector<std::uint8_t> buffer(65536);
  while (!g_stop) {
    int timeout_ms = 100;
    if (const auto next = line.nextRelease_s()) timeout_ms = std::max(0, static_cast<int>(std::ceil((*next - nowSeconds()) * 1000.0)));
    pollfd fds[2] = {{tap, POLLIN, 0}, {wire, POLLIN, 0}};
    if (poll(fds, 2, std::min(timeout_ms, 100)) < 0 && errno != EINTR) break;
    if (fds[0].revents & POLLIN) {
      for (ssize_t n; (n = read(tap, buffer.data(), buffer.size())) > 0;)
        line.push(std::vector<std::uint8_t>(buffer.begin(), buffer.begin() + n), nowSeconds());
    }
    if (fds[1].revents & POLLIN) {
      for (ssize_t n; (n = receiveFrame(wire, buffer)) > 0;) (void)!write(tap, buffer.data(), static_cast<std::size_t>(n));
    }
    for (const std::vector<std::uint8_t>& frame : line.popDue(nowSeconds())) (void)!send(wire, frame.data(), frame.size(), 0);
  }
  const auto& stats = line.stats();
  std::cerr << "murmur_link_delayer: " << stats.queued << " frames delayed, " << stats.released << " released, " << stats.dropped_full
            << " dropped (line full)\n";
  return 0;
}
