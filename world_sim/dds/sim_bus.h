#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "common/dds/dds_node.h"
#include "common/dds/typed_reader.h"
#include "common/dds/typed_writer.h"
#include "idl/clockPubSubTypes.h"

namespace murmur::world_sim {

/// What a robot told the simulator, converted from murmur::msg::Ack.
struct AckEvent {
  enum class Kind { kAck, kHello, kFrameMissing, kBye };
  Kind kind;
  std::uint16_t robot;
  std::uint16_t incarnation;
  std::uint32_t tick;
  std::uint32_t cmd_seq;
};

/// world_sim's side of the SIM domain: publishes the clock, receives acks. Thin adapter.
class SimBus {
 public:
  /// Creates the SIM participant and endpoints. Throws dds::DdsError.
  explicit SimBus(const dds::DdsConfig& config);

  /// Publishes tick `tick`; false if DDS refused it.
  bool publishClock(std::uint32_t tick, std::uint64_t stamp_ns, bool camera_tick, bool final_tick,
                    const std::vector<std::uint16_t>& live_robots);
  /// Waits up to `timeout_ms` for the next ack.
  std::optional<AckEvent> nextAck(int timeout_ms);

 private:
  dds::DdsNode node_;
  dds::TypedWriter<msg::ClockPubSubType> clock_writer_;
  dds::TypedReader<msg::AckPubSubType> ack_reader_;
};

}  // namespace murmur::world_sim
