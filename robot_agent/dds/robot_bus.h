#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "common/dds/dds_node.h"
#include "common/dds/depth_frame_conversion.h"
#include "common/dds/typed_reader.h"
#include "common/dds/typed_writer.h"
#include <Eigen/Geometry>

#include "idl/clockPubSubTypes.h"
#include "idl/depth_framePubSubTypes.h"
#include "idl/map_deltaPubSubTypes.h"
#include "idl/trajectory_cmdPubSubTypes.h"
#include "idl/view_deltaPubSubTypes.h"
#include "common/motion/poly_trajectory.h"
#include "robot_agent/dds/view_delta_codec.h"
#include "robot_agent/dds/map_delta_codec.h"
#include "idl/telemetryPubSubTypes.h"
#include "robot_agent/sharing/team_sync.h"

namespace murmur::robot_agent {

/// A tick as the robot sees it, converted from murmur::msg::Clock.
struct TickEvent {
  std::uint32_t tick = 0;
  std::uint64_t stamp_ns = 0;
  bool camera_tick = false;
  bool final_tick = false;
  bool includes_me = false;  ///< world_sim waits for this robot at this tick
};

/// One depth image from the robot's camera with its true poses.
using SensorFrame = dds::SensorFrame;

/// A robot's two DDS participants (SIM: its sensors and motors; TEAM: its radio) and their
/// endpoints. Thin adapter: converts between messages and plain values.
class RobotBus {
 public:
  /// Creates both participants and endpoints. Throws dds::DdsError.
  RobotBus(const dds::DdsConfig& config, std::uint16_t robot, std::uint16_t incarnation);

  /// Next tick, waiting at most `timeout_ms`.
  std::optional<TickEvent> nextTick(int timeout_ms);
  /// The depth frame of `tick`, waiting at most `timeout_ms`; older frames are discarded.
  std::optional<SensorFrame> frameFor(std::uint32_t tick, int timeout_ms);
  void sendHello();
  void sendAck(std::uint32_t tick, bool done = false);
  void sendFrameMissing(std::uint32_t tick);
  void sendBye(std::uint32_t tick);
  /// Publishes telemetry (best effort); the byte counters of this bus's writers are filled in.
  void publishTelemetry(msg::Telemetry telemetry);

  /// Encodes and publishes a map delta on TEAM; false if it could not be encoded or sent.
  bool publishMapDelta(const sharing::TeamDelta& delta);
  /// Map deltas received from teammates since the last call, decoded.
  std::vector<DecodedDelta> drainMapDeltas();
  /// Publishes a trajectory to world_sim; returns its seq (0 if it could not be sent).
  std::uint32_t publishTrajectory(const motion::PolyTrajectory& trajectory, std::uint32_t tick);
  /// Seq of the last trajectory sent (0 = none), announced in every ack.
  std::uint32_t lastCommandSeq() const { return cmd_seq_; }
  /// Publishes a view library delta on TEAM.
  bool publishViewDelta(const planning::ViewLibraryDelta& delta);
  /// Teammates' view deltas since the last call; malformed views counted in `rejected`.
  std::vector<planning::ViewLibraryDelta> drainViewDeltas(std::uint32_t& rejected);
  dds::WriterStats viewDeltaStats() const { return view_writer_.stats(); }

  /// Teammates' telemetry since the last call, as catch-up reports (own samples skipped).
  std::vector<sharing::PeerReport> drainPeerReports();
  /// Fills telemetry's team view from plain views.
  static void setTeamView(msg::Telemetry& telemetry, const std::vector<sharing::OwnerView>& views);

  /// Traffic of the map delta writer so far.
  dds::WriterStats mapDeltaStats() const { return map_writer_.stats(); }

  /// Waits (bounded) until what was written has left: call before the process exits.
  void flush(int timeout_ms);

  /// Traffic this robot produced on TEAM so far.
  dds::WriterStats telemetryStats() const { return telemetry_writer_.stats(); }

 private:
  void sendAckStatus(std::uint32_t tick, msg::AckStatus status);

  std::uint16_t robot_;
  std::uint16_t incarnation_;
  dds::DdsNode sim_;
  dds::DdsNode team_;
  dds::TypedReader<msg::ClockPubSubType> clock_reader_;
  dds::TypedWriter<msg::AckPubSubType> ack_writer_;
  dds::TypedReader<msg::DepthFramePubSubType> frame_reader_;
  std::optional<SensorFrame> early_frame_;  ///< a frame of a later tick that arrived first
  dds::TypedWriter<msg::TelemetryPubSubType> telemetry_writer_;
  dds::TypedReader<msg::TelemetryPubSubType> telemetry_reader_;
  dds::TypedWriter<msg::MapDeltaPubSubType> map_writer_;
  dds::TypedReader<msg::MapDeltaPubSubType> map_reader_;
  dds::TypedWriter<msg::TrajectoryCmdPubSubType> cmd_writer_;
  dds::TypedWriter<msg::ViewDeltaPubSubType> view_writer_;
  dds::TypedReader<msg::ViewDeltaPubSubType> view_reader_;
  std::uint32_t cmd_seq_ = 0;
};

}  // namespace murmur::robot_agent
