#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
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
#include "robot_agent/sharing/ingest_limiter.h"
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

/// Received TEAM samples admitted and dropped so far (rate and size limits, full queues).
struct IngestReport {
  std::map<sharing::SenderKey, sharing::IngestCounts> by_sender;  ///< per sending participant
  std::uint64_t untracked_dropped = 0;  ///< dropped: more senders than IngestLimiter::Config::max_senders
  std::uint64_t queue_dropped = 0;      ///< admitted but pushed out of a full receive queue
  std::uint64_t over_rate_samples = 0;  ///< sum over senders
  std::uint64_t too_large_samples = 0;  ///< sum over senders
};

/// A robot's two DDS participants (SIM: its sensors and motors; TEAM: its radio) and their
/// endpoints. Thin adapter: converts between messages and plain values. Every TEAM sample
/// from a teammate passes a per-sender sharing::IngestLimiter before it is queued.
class RobotBus {
 public:
  /// Seconds of a monotonic clock, read on DDS listener threads (must be thread-safe).
  using IngestClock = std::function<double()>;

  /// Creates both participants and endpoints; `ingest_clock_s` defaults to the steady clock
  /// (tests pass a fake one). Throws dds::DdsError.
  RobotBus(const dds::DdsConfig& config, std::uint16_t robot, std::uint16_t incarnation,
           const sharing::IngestLimiter::Config& ingest = {}, IngestClock ingest_clock_s = {});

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
  /// Readers (teammates', the monitor's, our own) the map delta writer has matched so far,
  /// re-matches included: when it grows a new path is open and a catch-up sent now reaches it.
  /// With DDS-Security a teammate's deltas can arrive well before our writer matches its
  /// reader; what was written before is then delivered from the writer's history (the map
  /// reader asks for it: dds.team.map_history, docs/security.md "Late paths").
  std::uint64_t mapReadersMatched() const { return map_writer_.readersMatchedTotal(); }

  /// Waits (bounded) until what was written has left: call before the process exits.
  void flush(int timeout_ms);

  /// Traffic this robot produced on TEAM so far.
  dds::WriterStats telemetryStats() const { return telemetry_writer_.stats(); }
  /// What the ingest limits admitted and dropped so far, per sender (thread-safe).
  IngestReport ingestReport() const;
  /// Remote TEAM participants authenticated and refused (zeros when unsecured).
  dds::AuthenticationStats authenticationStats() const { return team_.authenticationStats(); }
  /// The robot's TEAM participant, for the endpoints of other adapters (PointBus in E2/E4).
  dds::DdsNode& teamNode() { return team_; }

 private:
  void sendAckStatus(std::uint32_t tick, msg::AckStatus status);
  /// The limiter's decision for one received TEAM sample (own samples always pass).
  bool admit(const std::array<std::uint8_t, 16>& writer_guid, std::uint32_t bytes, std::uint16_t claimed_robot);
  template <class Message>
  typename dds::TypedReader<Message>::Admission admission() {
    return [this](const dds::Received<typename Message::type>& r) { return admit(r.writer_guid, r.serialized_bytes, r.message.robot()); };
  }

  std::uint16_t robot_;
  std::uint16_t incarnation_;
  mutable std::mutex ingest_mutex_;
  sharing::IngestLimiter limiter_;  ///< guarded by ingest_mutex_
  IngestClock ingest_clock_s_;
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
