#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/dds/dds_node.h"
#include "common/dds/typed_reader.h"
#include "common/dds/typed_writer.h"
#include "common/motion/poly_trajectory.h"
#include "common/sensor/depth_image.h"
#include "idl/clockPubSubTypes.h"
#include "idl/depth_framePubSubTypes.h"
#include "idl/trajectory_cmdPubSubTypes.h"

namespace murmur::world_sim {

/// What a robot told the simulator, converted from murmur::msg::Ack.
struct AckEvent {
  enum class Kind { kAck, kHello, kFrameMissing, kBye };
  Kind kind;
  bool done = false;  ///< kAck: the robot reports nothing left to explore (ACK_DONE)
  std::uint16_t robot;
  std::uint16_t incarnation;
  std::uint32_t tick;
  std::uint32_t cmd_seq;
};

/// A robot's trajectory command, validated and converted from murmur::msg::TrajectoryCmd.
struct CommandEvent {
  std::uint16_t robot;
  std::uint32_t seq;
  motion::PolyTrajectory trajectory;
};

/// One rendered image and what the robot needs to interpret it.
struct FrameOut {
  std::uint16_t robot;
  std::uint32_t tick;
  std::uint64_t stamp_ns;
  Eigen::Isometry3d T_W_B;
  sensor::DepthImage image;  ///< with the camera's pose T_W_C
};

/// world_sim's side of the SIM domain: publishes the clock and depth frames, receives acks
/// and trajectory commands. Thin adapter: converts and validates, nothing else.
class SimBus {
 public:
  /// Creates the SIM participant and endpoints for robots 1..robots. Throws dds::DdsError.
  SimBus(const dds::DdsConfig& config, int robots);

  /// Publishes tick `tick`; false if DDS refused it.
  bool publishClock(std::uint32_t tick, std::uint64_t stamp_ns, bool camera_tick, bool final_tick,
                    const std::vector<std::uint16_t>& live_robots);
  /// Publishes one robot's depth frame on its own topic; false if refused or unknown robot.
  bool publishFrame(const FrameOut& frame);
  /// Waits up to `timeout_ms` for the next ack.
  std::optional<AckEvent> nextAck(int timeout_ms);
  /// Every command received since the last call; malformed ones are dropped and counted.
  std::vector<CommandEvent> drainCommands();
  /// Commands rejected so far, with the reason of the last one.
  std::uint64_t rejectedCommands() const { return rejected_commands_; }
  const std::string& lastRejection() const { return last_rejection_; }

 private:
  std::optional<CommandEvent> convert(const msg::TrajectoryCmd& cmd, std::uint16_t topic_robot);

  dds::DdsNode node_;
  dds::TypedWriter<msg::ClockPubSubType> clock_writer_;
  dds::TypedReader<msg::AckPubSubType> ack_reader_;
  std::map<std::uint16_t, std::unique_ptr<dds::TypedWriter<msg::DepthFramePubSubType>>> frame_writers_;
  std::map<std::uint16_t, std::unique_ptr<dds::TypedReader<msg::TrajectoryCmdPubSubType>>> cmd_readers_;
  msg::DepthFrame frame_msg_;  ///< reused: depth buffers are large
  std::uint64_t rejected_commands_ = 0;
  std::string last_rejection_;
};

}  // namespace murmur::world_sim
