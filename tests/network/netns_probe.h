#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace murmur::testing {

/// A UDP socket created inside network namespace `ns` (the calling thread enters it for the
/// socket() call only), bound to address:port. -1 on failure.
int udpSocketIn(const std::string& ns, const std::string& address, int port);

/// What a paced UDP stream from one socket to an address delivered.
struct StreamResult {
  int sent = 0;
  int received = 0;
  double first_rx_s = 0.0;               ///< kernel arrival time of the first datagram, CLOCK_REALTIME s
  double last_rx_s = 0.0;                ///< kernel arrival time of the last datagram
  std::uint64_t received_bytes = 0;      ///< UDP payload bytes
  std::vector<double> latency_ms;        ///< one-way latency of each arrival (same clock)
};

/// Sends `count` datagrams of `payload_bytes` every `interval_us` from `tx` to address:port
/// and receives them on `rx`, waiting `drain_s` after the last send. Each payload carries its
/// send time, so arrivals give one-way latencies.
StreamResult runStream(int tx, int rx, const std::string& address, int port, int count, int payload_bytes, int interval_us, double drain_s);

/// The reason namespaces cannot be used here, or nullopt.
std::optional<std::string> netnsUnavailable();

/// A namespace prefix unique to this test process.
std::string testPrefix();

}  // namespace murmur::testing
