#include "robot_agent/dds/robot_bus.h"


#include <algorithm>
#include <cmath>
#include <chrono>
#include <thread>
#include <string>
#include <utility>

namespace murmur::robot_agent {

RobotBus::RobotBus(const dds::DdsConfig& config, std::uint16_t robot, std::uint16_t incarnation,
                   const sharing::IngestLimiter::Config& ingest, IngestClock ingest_clock_s)
    : robot_(robot),
      incarnation_(incarnation),
      limiter_(ingest),
      ingest_clock_s_(ingest_clock_s ? std::move(ingest_clock_s)
                                     : IngestClock([] { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); })),
      sim_(dds::Domain::kSim, config, "robot_" + std::to_string(robot) + "_sim"),
      team_(dds::Domain::kTeam, config, "robot_" + std::to_string(robot)),
      clock_reader_(sim_, dds::Topic::kClock, 16),
      ack_writer_(sim_, dds::Topic::kAck),
      frame_reader_(sim_, dds::Topic::kDepthFrame, 4, robot),
      telemetry_writer_(team_, dds::Topic::kTelemetry),
      telemetry_reader_(team_, dds::Topic::kTelemetry, 256, 0, admission<msg::TelemetryPubSubType>()),
      map_writer_(team_, dds::Topic::kMapDelta),
      map_reader_(team_, dds::Topic::kMapDelta, 4096, 0, admission<msg::MapDeltaPubSubType>(), dds::Durability::kHistory),
      cmd_writer_(sim_, dds::Topic::kTrajectoryCmd, robot),
      view_writer_(team_, dds::Topic::kViewDelta),
      view_reader_(team_, dds::Topic::kViewDelta, 1024, 0, admission<msg::ViewDeltaPubSubType>()) {}

bool RobotBus::admit(const std::array<std::uint8_t, 16>& writer_guid, std::uint32_t bytes, std::uint16_t claimed_robot) {
  sharing::SenderKey sender{};
  std::copy_n(writer_guid.begin(), sender.size(), sender.begin());
  // Our own samples come back on the shared topics and are skipped when drained: not charged.
  const auto& own = team_.participant()->guid().guidPrefix.value;
  if (std::equal(sender.begin(), sender.end(), own)) return true;
  const double now_s = ingest_clock_s_();
  std::lock_guard<std::mutex> lock(ingest_mutex_);
  return limiter_.admit(sender, bytes, now_s, claimed_robot) == sharing::IngestVerdict::kAccepted;
}

IngestReport RobotBus::ingestReport() const {
  IngestReport report;
  {
    std::lock_guard<std::mutex> lock(ingest_mutex_);
    report.by_sender = limiter_.counts();
    report.untracked_dropped = limiter_.untrackedDropped();
  }
  for (const auto& [sender, counts] : report.by_sender) {
    report.over_rate_samples += counts.over_rate_samples;
    report.too_large_samples += counts.too_large_samples;
  }
  report.queue_dropped = map_reader_.queue().dropped() + view_reader_.queue().dropped() + telemetry_reader_.queue().dropped();
  return report;
}

std::uint32_t RobotBus::publishTrajectory(const motion::PolyTrajectory& trajectory, std::uint32_t tick) {
  msg::TrajectoryCmd cmd;
  cmd.robot(robot_);
  cmd.seq(cmd_seq_ + 1);
  cmd.tick(tick);
  cmd.start_stamp_ns(static_cast<std::uint64_t>(std::llround(trajectory.startTime() * 1e9)));
  for (const motion::PolySegment& seg : trajectory.segments()) {
    if (cmd.segments().size() == 64) break;  // IDL bound; plans have a handful of segments
    msg::PolySegment s;
    s.duration_s(static_cast<float>(seg.duration_s));
    for (std::size_t k = 0; k < 6; ++k) {
      s.cx()[k] = static_cast<float>(seg.coeffs[0][k]);
      s.cy()[k] = static_cast<float>(seg.coeffs[1][k]);
      s.cz()[k] = static_cast<float>(seg.coeffs[2][k]);
      s.cyaw()[k] = static_cast<float>(seg.coeffs[3][k]);
    }
    cmd.segments().push_back(s);
  }
  if (!cmd_writer_.write(cmd)) return 0;
  return ++cmd_seq_;
}

bool RobotBus::publishViewDelta(const planning::ViewLibraryDelta& delta) {
  return view_writer_.write(ViewDeltaCodec::encode(delta));
}

std::vector<planning::ViewLibraryDelta> RobotBus::drainViewDeltas(std::uint32_t& rejected) {
  std::vector<planning::ViewLibraryDelta> out;
  for (auto& received : view_reader_.queue().drain()) {
    if (received.message.robot() == robot_) continue;
    out.push_back(ViewDeltaCodec::decode(received.message, rejected));
  }
  return out;
}

bool RobotBus::publishMapDelta(const sharing::TeamDelta& delta) {
  const std::optional<msg::MapDelta> message = MapDeltaCodec::encode(delta);
  return message && map_writer_.write(*message);
}

std::vector<DecodedDelta> RobotBus::drainMapDeltas() {
  std::vector<DecodedDelta> out;
  for (auto& received : map_reader_.queue().drain()) {
    if (received.message.robot() == robot_) continue;  // our own samples come back on the shared topic
    out.push_back(MapDeltaCodec::decode(received.message));
  }
  return out;
}

std::vector<sharing::PeerReport> RobotBus::drainPeerReports() {
  std::vector<sharing::PeerReport> out;
  for (auto& received : telemetry_reader_.queue().drain()) {
    const msg::Telemetry& t = received.message;
    if (t.robot() == robot_) continue;
    sharing::PeerReport report;
    report.robot = t.robot();
    report.incarnation = t.incarnation();
    report.store_count = t.components();
    report.store_digest = t.map_digest();
    report.stopping = t.state() == msg::STATE_STOPPING || t.state() == msg::STATE_FINISHED;
    for (const msg::OwnerView& v : t.team_view()) {
      sharing::OwnerView view;
      view.robot = v.robot();
      view.incarnation = v.incarnation();
      view.last_seq = v.last_seq();
      view.components = sharing::StoreDigest::fromParts(v.components(), v.components_hash());
      view.contributions = sharing::StoreDigest::fromParts(v.contributions(), v.contributions_hash());
      report.views.push_back(view);
    }
    out.push_back(std::move(report));
  }
  return out;
}

void RobotBus::setTeamView(msg::Telemetry& telemetry, const std::vector<sharing::OwnerView>& views) {
  telemetry.team_view().clear();
  for (const sharing::OwnerView& v : views) {
    if (telemetry.team_view().size() == 64) break;  // IDL bound
    msg::OwnerView w;
    w.robot(v.robot);
    w.incarnation(v.incarnation);
    w.last_seq(v.last_seq);
    w.components(static_cast<std::uint32_t>(v.components.count()));
    w.components_hash(v.components.value());
    w.contributions(static_cast<std::uint32_t>(v.contributions.count()));
    w.contributions_hash(v.contributions.value());
    telemetry.team_view().push_back(w);
  }
}

std::optional<TickEvent> RobotBus::nextTick(int timeout_ms) {
  auto received = clock_reader_.queue().popFor(std::chrono::milliseconds(timeout_ms));
  if (!received) return std::nullopt;
  const msg::Clock& clock = received->message;
  TickEvent tick;
  tick.tick = clock.tick();
  tick.stamp_ns = clock.stamp_ns();
  tick.camera_tick = clock.camera_tick();
  tick.final_tick = clock.final_tick();
  const auto& live = clock.live_robots();
  tick.includes_me = std::find(live.begin(), live.end(), robot_) != live.end();
  return tick;
}

namespace {


}  // namespace

std::optional<SensorFrame> RobotBus::frameFor(std::uint32_t tick, int timeout_ms) {
  if (early_frame_ && early_frame_->tick == tick) return std::exchange(early_frame_, std::nullopt);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < deadline) {
    auto received = frame_reader_.queue().popFor(std::chrono::milliseconds(5));
    if (!received) continue;
    if (received->message.tick() == tick) return dds::toSensorFrame(std::move(received->message));
    if (received->message.tick() > tick) {
      early_frame_ = dds::toSensorFrame(std::move(received->message));
      return std::nullopt;
    }
  }
  return std::nullopt;
}

void RobotBus::sendAckStatus(std::uint32_t tick, msg::AckStatus status) {
  msg::Ack ack;
  ack.robot(robot_);
  ack.incarnation(incarnation_);
  ack.tick(tick);
  ack.cmd_seq(cmd_seq_);
  ack.status(status);
  ack_writer_.write(ack);
}

void RobotBus::sendHello() { sendAckStatus(0, msg::ACK_HELLO); }
void RobotBus::sendAck(std::uint32_t tick, bool done) { sendAckStatus(tick, done ? msg::ACK_DONE : msg::ACK_OK); }
void RobotBus::sendFrameMissing(std::uint32_t tick) { sendAckStatus(tick, msg::ACK_FRAME_MISSING); }
void RobotBus::sendBye(std::uint32_t tick) { sendAckStatus(tick, msg::ACK_BYE); }

void RobotBus::publishTelemetry(msg::Telemetry telemetry) {
  const dds::WriterStats own = telemetry_writer_.stats();
  telemetry.telemetry_samples(own.samples + 1);
  telemetry.telemetry_bytes(own.payload_bytes + telemetry_writer_.serializedSize(telemetry));
  telemetry_writer_.write(telemetry);
}

}  // namespace murmur::robot_agent

namespace murmur::robot_agent {

void RobotBus::flush(int timeout_ms) {
  ack_writer_.waitForAcknowledgments(timeout_ms);
  map_writer_.waitForAcknowledgments(timeout_ms);
  view_writer_.waitForAcknowledgments(timeout_ms);
  // Telemetry is best effort and published asynchronously: give its thread a moment.
  telemetry_writer_.waitForAcknowledgments(timeout_ms);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

}  // namespace murmur::robot_agent
