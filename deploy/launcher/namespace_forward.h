#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace murmur::launch {

/// Makes a TCP service on the loopback of a named network namespace (`ip netns`) reachable from
/// this process's own: listens on 127.0.0.1:host_port here and joins each connection to
/// 127.0.0.1:port inside the namespace, copying bytes both ways until either side closes. The
/// dashboard of a namespace run lives in the run's host namespace, where no browser on the
/// machine can reach it; this is its way out. A connection's inner socket is made by a thread
/// that entered the namespace (setns), so nothing else of the process changes namespace.
class NamespaceForward {
 public:
  /// Starts listening; host_port 0 takes a free port. Throws std::runtime_error naming the
  /// problem (no such namespace, the port is taken).
  NamespaceForward(const std::string& netns, std::uint16_t port, std::uint16_t host_port);
  /// Stops listening, closes every connection and joins their threads.
  ~NamespaceForward();
  NamespaceForward(const NamespaceForward&) = delete;
  NamespaceForward& operator=(const NamespaceForward&) = delete;

  /// The port listened on here.
  std::uint16_t hostPort() const { return host_port_; }
  /// Connections accepted so far.
  std::uint64_t connections() const { return connections_.load(); }

 private:
  struct Connection {
    std::thread thread;
    std::shared_ptr<std::atomic<bool>> done;
  };
  void acceptLoop();
  void serve(int client_fd);

  std::string netns_path_;
  std::uint16_t port_;
  std::uint16_t host_port_ = 0;
  int listen_fd_ = -1;
  int stop_pipe_[2] = {-1, -1};  ///< written once to wake every poll at shutdown
  std::atomic<std::uint64_t> connections_{0};
  std::mutex threads_mutex_;
  std::vector<Connection> threads_;
  std::thread acceptor_;
};

}  // namespace murmur::launch
