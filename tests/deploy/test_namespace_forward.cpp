// NamespaceForward: a service on the loopback of a network namespace, reached from the test's
// own namespace through the forward (and not without it).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <thread>

#include "deploy/launcher/namespace_forward.h"
#include "deploy/netns/netns_host.h"

namespace murmur::launch {
namespace {

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

/// A throw-away namespace with its loopback up, removed at the end.
struct ScratchNamespace {
  std::string name = "mmtfw" + std::to_string(getpid() % 1000000);
  bool ok = false;
  ScratchNamespace() {
    ok = std::system(("ip netns add " + name + " && ip -n " + name + " link set lo up").c_str()) == 0;
  }
  ~ScratchNamespace() { [[maybe_unused]] const int r = std::system(("ip netns del " + name + " 2>/dev/null").c_str()); }
};

/// Listens on 127.0.0.1 inside `ns` (a free port, returned through `port`) and answers each of
/// `n` connections' first message with "pong:" and that message.
std::thread echoInside(const std::string& ns, int n, std::uint16_t& port, bool& listening) {
  int ready[2];
  EXPECT_EQ(::pipe(ready), 0);
  std::thread t([ns, n, &port, &listening, ready] {
    const int fd = ::open(("/run/netns/" + ns).c_str(), O_RDONLY);
    listening = fd >= 0 && ::setns(fd, CLONE_NEWNET) == 0;
    if (fd >= 0) ::close(fd);
    const int s = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a = loopback(0);
    listening = listening && ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 && ::listen(s, 4) == 0;
    socklen_t len = sizeof a;
    ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
    const char x = 1;
    [[maybe_unused]] const ssize_t w = ::write(ready[1], &x, 1);
    for (int i = 0; listening && i < n; ++i) {
      const int c = ::accept(s, nullptr, nullptr);
      char buf[256];
      const ssize_t r = ::recv(c, buf, sizeof buf, 0);
      const std::string reply = "pong:" + std::string(buf, static_cast<std::size_t>(std::max<ssize_t>(r, 0)));
      [[maybe_unused]] const ssize_t sent = ::send(c, reply.data(), reply.size(), MSG_NOSIGNAL);
      ::close(c);
    }
    ::close(s);
  });
  char x;
  [[maybe_unused]] const ssize_t r = ::read(ready[0], &x, 1);
  ::close(ready[0]);
  ::close(ready[1]);
  return t;
}

/// Sends `message` to 127.0.0.1:port here and returns the reply ("" if it cannot connect).
std::string ask(std::uint16_t port, const std::string& message) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  const sockaddr_in a = loopback(port);
  if (::connect(s, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    ::close(s);
    return "";
  }
  [[maybe_unused]] const ssize_t w = ::send(s, message.data(), message.size(), MSG_NOSIGNAL);
  std::string reply;
  char buf[256];
  for (ssize_t r; (r = ::recv(s, buf, sizeof buf, 0)) > 0;) reply.append(buf, static_cast<std::size_t>(r));
  ::close(s);
  return reply;
}

TEST(NamespaceForward, AServiceInsideANamespaceIsReachedThroughTheForwardOnly) {
  if (const auto reason = netns::NetnsHost::unavailableReason()) GTEST_SKIP() << "network namespaces unavailable: " << *reason;
  ScratchNamespace ns;
  ASSERT_TRUE(ns.ok) << "could not make namespace " << ns.name;
  std::uint16_t inner_port = 0;
  bool listening = false;
  std::thread server = echoInside(ns.name, 2, inner_port, listening);
  ASSERT_TRUE(listening);
  {
    NamespaceForward forward(ns.name, inner_port, 0);
    ASSERT_NE(forward.hostPort(), 0);
    // Not reachable here directly (another namespace's loopback) unless something of ours
    // happens to hold that port number.
    if (forward.hostPort() != inner_port) EXPECT_EQ(ask(inner_port, "direct"), "");
    EXPECT_EQ(ask(forward.hostPort(), "ping"), "pong:ping");
    EXPECT_EQ(ask(forward.hostPort(), "again"), "pong:again");
    EXPECT_EQ(forward.connections(), 2U);
  }
  server.join();
}

TEST(NamespaceForward, ANamespaceThatDoesNotExistIsAClearError) {
  try {
    NamespaceForward forward("murmur-no-such-namespace", 8088, 0);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("murmur-no-such-namespace"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace murmur::launch
