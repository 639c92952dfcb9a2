#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <vector>

namespace murmur::world_sim {

/// What happened to a robot, for logs and the run summary.
enum class RobotEventKind { kJoined, kRestarted, kLeft, kDeclaredDead };

struct RobotEvent {
  RobotEventKind kind;
  std::uint16_t robot;
  std::uint16_t incarnation;
  std::uint32_t tick;  ///< tick at which it happened
};

/// Per-robot lockstep bookkeeping (reported in the run summary).
struct RobotRecord {
  enum class State { kPending, kLive, kDead, kLeft };
  State state = State::kPending;
  std::uint16_t incarnation = 0;
  std::uint32_t joined_tick = 0;      ///< first tick it was waited for
  std::uint32_t acked_ticks = 0;      ///< acks received for ticks it was waited for
  std::uint32_t out_of_order = 0;     ///< acks for a tick other than the one expected next
  std::uint32_t last_acked_tick = 0;
  std::optional<std::uint32_t> dead_at_tick;
  std::uint32_t restarts = 0;
};

/// Decides when a lockstep tick is complete (docs/architecture.md): every live robot has
/// acked it, or has been silent for longer than the ack timeout and is declared dead so that
/// one crash never hangs the team. Pure: the caller passes the time (wall seconds).
class LockstepCoordinator {
 public:
  struct Config {
    double ack_timeout_s = 10.0;  ///< silence after which a robot is declared dead
  };

  explicit LockstepCoordinator(Config config) : config_(config) {}

  /// A robot announced itself (start or restart with a new incarnation). It is waited for
  /// from the next tick that begins. Duplicate hellos are ignored.
  void onHello(std::uint16_t robot, std::uint16_t incarnation);
  /// A robot acknowledged `tick`. Acks of stale incarnations or dead robots are ignored.
  void onAck(std::uint16_t robot, std::uint16_t incarnation, std::uint32_t tick, double now_s);
  /// A robot is leaving cleanly: stop waiting for it.
  void onBye(std::uint16_t robot, std::uint16_t incarnation);

  /// Starts `tick`: pending robots become live, and every live robot is awaited.
  void beginTick(std::uint32_t tick, double now_s);
  /// True when every awaited robot acked the current tick. Robots silent for longer than the
  /// timeout are declared dead here (an event is recorded).
  bool tickComplete(double now_s);

  /// Robots awaited at the current tick, ascending.
  std::vector<std::uint16_t> liveRobots() const;
  /// Robots that said hello and are not dead or gone (pending or live).
  std::size_t presentCount() const;
  /// Events since the last call, oldest first.
  std::vector<RobotEvent> takeEvents();
  const std::map<std::uint16_t, RobotRecord>& records() const { return records_; }
  std::uint32_t currentTick() const { return tick_; }

 private:
  Config config_;
  std::uint32_t tick_ = 0;
  double tick_start_s_ = 0.0;
  std::map<std::uint16_t, RobotRecord> records_;
  std::map<std::uint16_t, double> last_heard_s_;
  std::set<std::uint16_t> awaited_;
  std::vector<RobotEvent> events_;
};

}  // namespace murmur::world_sim
