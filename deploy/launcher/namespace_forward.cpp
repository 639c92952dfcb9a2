#include "deploy/launcher/namespace_forward.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace murmur::launch {
namespace {

constexpr std::size_t kMaxConnections = 64;  ///< a dashboard needs a handful

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

/// Writes all of `n` bytes (false if the peer is gone).
bool writeAll(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::send(fd, data, n, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace

NamespaceForward::NamespaceForward(const std::string& netns, std::uint16_t port, std::uint16_t host_port)
    : netns_path_("/run/netns/" + netns), port_(port) {
  if (!std::filesystem::exists(netns_path_))
    throw std::runtime_error("no network namespace '" + netns + "' (" + netns_path_ + " does not exist)");
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a = loopback(host_port);
  if (listen_fd_ < 0 || ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listen_fd_, 16) != 0) {
    const std::string why = std::strerror(errno);
    if (listen_fd_ >= 0) ::close(listen_fd_);
    throw std::runtime_error("cannot listen on 127.0.0.1:" + std::to_string(host_port) + ": " + why);
  }
  socklen_t len = sizeof a;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
  host_port_ = ntohs(a.sin_port);
  if (::pipe2(stop_pipe_, O_CLOEXEC) != 0) {
    ::close(listen_fd_);
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  acceptor_ = std::thread([this] { acceptLoop(); });
}

NamespaceForward::~NamespaceForward() {
  const char x = 1;
  [[maybe_unused]] const ssize_t w = ::write(stop_pipe_[1], &x, 1);
  acceptor_.join();
  {
    std::lock_guard<std::mutex> lock(threads_mutex_);
    for (Connection& c : threads_) c.thread.join();
  }
  ::close(listen_fd_);
  ::close(stop_pipe_[0]);
  ::close(stop_pipe_[1]);
}

void NamespaceForward::acceptLoop() {
  for (;;) {
    pollfd fds[2] = {{listen_fd_, POLLIN, 0}, {stop_pipe_[0], POLLIN, 0}};
    if (::poll(fds, 2, -1) < 0 && errno != EINTR) return;
    if (fds[1].revents != 0) return;
    if ((fds[0].revents & POLLIN) == 0) continue;
    const int client = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (client < 0) continue;
    std::lock_guard<std::mutex> lock(threads_mutex_);
    for (auto it = threads_.begin(); it != threads_.end();) {  // join the connections that ended
      if (it->done->load()) {
        it->thread.join();
        it = threads_.erase(it);
      } else {
        ++it;
      }
    }
    if (threads_.size() >= kMaxConnections) {
      ::close(client);
      continue;
    }
    ++connections_;
    auto done = std::make_shared<std::atomic<bool>>(false);
    threads_.push_back({std::thread([this, client, done] {
                          serve(client);
                          done->store(true);
                        }),
                        done});
  }
}

void NamespaceForward::serve(int client_fd) {
  // Enter the namespace on this thread only, then make the inner socket there.
  int inner = -1;
  if (const int ns = ::open(netns_path_.c_str(), O_RDONLY | O_CLOEXEC); ns >= 0) {
    if (::setns(ns, CLONE_NEWNET) == 0) {
      inner = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
      const sockaddr_in a = loopback(port_);
      if (inner >= 0 && ::connect(inner, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
        ::close(inner);
        inner = -1;
      }
    }
    ::close(ns);
  }
  if (inner < 0) {
    ::close(client_fd);
    return;
  }
  char buf[16384];
  for (bool open = true; open;) {
    pollfd fds[3] = {{client_fd, POLLIN, 0}, {inner, POLLIN, 0}, {stop_pipe_[0], POLLIN, 0}};
    if (::poll(fds, 3, -1) < 0 && errno != EINTR) break;
    if (fds[2].revents != 0) break;
    for (int k = 0; k < 2 && open; ++k) {
      if (fds[k].revents == 0) continue;
      const ssize_t r = ::recv(fds[k].fd, buf, sizeof buf, 0);
      if (r < 0 && errno == EINTR) continue;
      open = r > 0 && writeAll(k == 0 ? inner : client_fd, buf, static_cast<std::size_t>(r));
    }
  }
  ::close(inner);
  ::close(client_fd);
}

}  // namespace murmur::launch
