#include "world_sim/app/lockstep_coordinator.h"

namespace murmur::world_sim {

using State = RobotRecord::State;

void LockstepCoordinator::onHello(std::uint16_t robot, std::uint16_t incarnation) {
  auto [it, inserted] = records_.try_emplace(robot);
  RobotRecord& r = it->second;
  if (!inserted && r.incarnation == incarnation && r.state != State::kLeft) {
    // Repeated hello of the same incarnation: a robot that was declared dead may come back
    // (it was only slow); otherwise nothing changes.
    if (r.state == State::kDead) r.state = State::kPending;
    return;
  }
  if (!inserted) {
    ++r.restarts;
    awaited_.erase(robot);
    events_.push_back({RobotEventKind::kRestarted, robot, incarnation, tick_});
  }
  r.state = State::kPending;
  r.incarnation = incarnation;
  r.dead_at_tick.reset();
}

void LockstepCoordinator::onAck(std::uint16_t robot, std::uint16_t incarnation, std::uint32_t tick, double now_s) {
  auto it = records_.find(robot);
  if (it == records_.end() || it->second.incarnation != incarnation) return;
  RobotRecord& r = it->second;
  if (r.state != State::kLive) return;
  last_heard_s_[robot] = now_s;
  if (tick != tick_ || !awaited_.count(robot)) {
    if (tick != r.last_acked_tick) ++r.out_of_order;  // duplicates are harmless, reordering is not
    return;
  }
  if (r.acked_ticks > 0 && tick != r.last_acked_tick + 1) ++r.out_of_order;
  ++r.acked_ticks;
  r.last_acked_tick = tick;
  awaited_.erase(robot);
}

void LockstepCoordinator::onBye(std::uint16_t robot, std::uint16_t incarnation) {
  auto it = records_.find(robot);
  if (it == records_.end() || it->second.incarnation != incarnation || it->second.state == State::kLeft) return;
  it->second.state = State::kLeft;
  awaited_.erase(robot);
  events_.push_back({RobotEventKind::kLeft, robot, incarnation, tick_});
}

void LockstepCoordinator::beginTick(std::uint32_t tick, double now_s) {
  tick_ = tick;
  tick_start_s_ = now_s;
  awaited_.clear();
  for (auto& [robot, r] : records_) {
    if (r.state == State::kPending) {
      r.state = State::kLive;
      r.joined_tick = tick;
      r.acked_ticks = 0;
      r.last_acked_tick = 0;
      events_.push_back({RobotEventKind::kJoined, robot, r.incarnation, tick});
    }
    if (r.state == State::kLive) {
      awaited_.insert(robot);
      last_heard_s_[robot] = now_s;  // the timeout counts from the start of the tick
    }
  }
}

bool LockstepCoordinator::tickComplete(double now_s) {
  for (auto it = awaited_.begin(); it != awaited_.end();) {
    const std::uint16_t robot = *it;
    if (now_s - last_heard_s_[robot] > config_.ack_timeout_s) {
      RobotRecord& r = records_[robot];
      r.state = State::kDead;
      r.dead_at_tick = tick_;
      events_.push_back({RobotEventKind::kDeclaredDead, robot, r.incarnation, tick_});
      it = awaited_.erase(it);
    } else {
      ++it;
    }
  }
  return awaited_.empty();
}

std::vector<std::uint16_t> LockstepCoordinator::liveRobots() const {
  std::vector<std::uint16_t> live;
  for (const auto& [robot, r] : records_)
    if (r.state == State::kLive) live.push_back(robot);
  return live;
}

std::size_t LockstepCoordinator::presentCount() const {
  std::size_t n = 0;
  for (const auto& [robot, r] : records_) n += (r.state == State::kLive || r.state == State::kPending) ? 1 : 0;
  return n;
}

std::vector<RobotEvent> LockstepCoordinator::takeEvents() {
  std::vector<RobotEvent> out;
  out.swap(events_);
  return out;
}

}  // namespace murmur::world_sim
