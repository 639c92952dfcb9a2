#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "common/dds/dds_node.h"
#include "common/dds/typed_reader.h"
#include "common/dds/typed_writer.h"
#include "common/wire/map_wire.h"
#include "idl/clockPubSubTypes.h"
#include "idl/depth_framePubSubTypes.h"
#include "idl/map_deltaPubSubTypes.h"
#include "idl/point_deltaPubSubTypes.h"
#include "idl/telemetryPubSubTypes.h"
#include "idl/trajectory_cmdPubSubTypes.h"
#include "idl/view_deltaPubSubTypes.h"
#include "tests/support/test_domain.h"

namespace murmur::msg {
namespace {

using dds::Domain;
using dds::Topic;

class IdlRoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Force real serialization: in-process delivery would hand over the C++ object.
    eprosima::fastrtps::LibrarySettingsAttributes settings;
    settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  }

  void SetUp() override {
    config_.sim_domain = domains_.sim();
    config_.team_domain = domains_.team();
  }

  /// Writes `message` from one participant and reads it in another; returns what arrived.
  template <class PubSubType>
  typename PubSubType::type roundTrip(Topic topic, const typename PubSubType::type& message) {
    const Domain domain = dds::domainOf(topic);
    dds::DdsNode tx(domain, config_, "tx");
    dds::DdsNode rx(domain, config_, "rx");
    dds::TypedReader<PubSubType> reader(rx, topic, 16, 1);
    dds::TypedWriter<PubSubType> writer(tx, topic, 1);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (writer.matchedReaders() == 0 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    EXPECT_GT(writer.matchedReaders(), 0) << "no match on " << writer.topicName();
    // Best-effort topics may lose a sample: write until one arrives.
    while (std::chrono::steady_clock::now() < deadline) {
      writer.write(message);
      if (auto got = reader.queue().popFor(std::chrono::milliseconds(200))) {
        EXPECT_EQ(got->serialized_bytes, writer.serializedSize(message));
        return got->message;
      }
    }
    ADD_FAILURE() << "nothing received on " << writer.topicName();
    return {};
  }

  testing::TestDomains domains_;
  dds::DdsConfig config_;
};

Pose pose(float base) {
  Pose p;
  p.position_m().x(base);
  p.position_m().y(base + 1.5F);
  p.position_m().z(-base);
  p.qw(0.5F);
  p.qx(-0.5F);
  p.qy(0.5F);
  p.qz(-0.5F);
  return p;
}

GmmComponent component(std::uint32_t i) {
  GmmComponent c;
  c.counter(1000 + i);
  c.support(160.5F + static_cast<float>(i));
  c.mean_mm({static_cast<std::int16_t>(i), static_cast<std::int16_t>(-32000), 32000});
  c.chol_f16({0x3C00, 0x0001, 0x3800, 0x8001, 0x7BFF, 0x2E66});
  c.origin(static_cast<std::uint8_t>(i % 3));
  c.flags(static_cast<std::uint8_t>(i % 2));
  return c;
}

MapDelta mapDelta(std::size_t components) {
  MapDelta d;
  d.robot(2);
  d.incarnation(7);
  d.seq(42);
  d.stamp_ns(123456789012ULL);
  for (int i = 0; i < 3; ++i) {
    Vec3f o;
    o.x(static_cast<float>(i));
    o.y(2.0F);
    o.z(-1.25F);
    d.origins().push_back(o);
  }
  for (std::size_t i = 0; i < components; ++i) d.added().push_back(component(static_cast<std::uint32_t>(i)));
  return d;
}

TEST_F(IdlRoundTrip, Clock) {
  Clock c;
  c.tick(77);
  c.stamp_ns(7700000000ULL);
  c.camera_tick(true);
  c.final_tick(false);
  c.live_robots({1, 2, 16});
  EXPECT_EQ(roundTrip<ClockPubSubType>(Topic::kClock, c), c);
}

TEST_F(IdlRoundTrip, Ack) {
  Ack a;
  a.robot(3);
  a.incarnation(2);
  a.tick(99);
  a.cmd_seq(12);
  a.status(ACK_FRAME_MISSING);
  EXPECT_EQ(roundTrip<AckPubSubType>(Topic::kAck, a), a);
}

TEST_F(IdlRoundTrip, DepthFrame) {
  DepthFrame f;
  f.robot(1);
  f.camera(0);
  f.tick(5);
  f.stamp_ns(500000000ULL);
  f.T_W_B(pose(1.0F));
  f.T_W_C(pose(2.0F));
  f.fx(160.0F);
  f.fy(160.0F);
  f.cx(80.0F);
  f.cy(60.0F);
  f.max_range_m(10.0F);
  f.width(160);
  f.height(120);
  f.depth_mm().resize(160 * 120);
  for (std::size_t i = 0; i < f.depth_mm().size(); ++i) f.depth_mm()[i] = static_cast<std::uint16_t>(i * 7);
  EXPECT_EQ(roundTrip<DepthFramePubSubType>(Topic::kDepthFrame, f), f);
}

TEST_F(IdlRoundTrip, TrajectoryCmd) {
  TrajectoryCmd t;
  t.robot(1);
  t.seq(4);
  t.tick(40);
  t.start_stamp_ns(4000000000ULL);
  for (int s = 0; s < 3; ++s) {
    PolySegment seg;
    seg.duration_s(0.5F * static_cast<float>(s + 1));
    for (std::size_t k = 0; k < 6; ++k) {
      seg.cx()[k] = static_cast<float>(k);
      seg.cy()[k] = -static_cast<float>(k);
      seg.cz()[k] = 0.1F * static_cast<float>(k);
      seg.cyaw()[k] = static_cast<float>(s);
    }
    t.segments().push_back(seg);
  }
  EXPECT_EQ(roundTrip<TrajectoryCmdPubSubType>(Topic::kTrajectoryCmd, t), t);
}

TEST_F(IdlRoundTrip, MapDelta) {
  MapDelta d = mapDelta(100);
  SupportBatch batch;
  batch.owner_robot(1);
  batch.owner_incarnation(3);
  for (std::uint32_t i = 0; i < 10; ++i) {
    SupportUpdate u;
    u.counter(i);
    u.support(10.0F * static_cast<float>(i));
    batch.updates().push_back(u);
  }
  d.support_batches().push_back(batch);
  EXPECT_EQ(roundTrip<MapDeltaPubSubType>(Topic::kMapDelta, d), d);
}

TEST_F(IdlRoundTrip, ViewDelta) {
  ViewDelta d;
  d.robot(2);
  d.incarnation(1);
  d.seq(8);
  d.stamp_ns(1);
  View v;
  v.id(0x0002000100000005ULL);
  v.x_m(1.0F);
  v.y_m(2.0F);
  v.z_m(1.5F);
  v.yaw_rad(-3.1F);
  v.gain_bits(420.0F);
  d.upsert().push_back(v);
  d.removed().push_back(0x0001000100000009ULL);
  EXPECT_EQ(roundTrip<ViewDeltaPubSubType>(Topic::kViewDelta, d), d);
}

TEST_F(IdlRoundTrip, PointDelta) {
  PointDelta d;
  d.robot(3);
  d.incarnation(1);
  d.seq(2);
  d.stamp_ns(3);
  d.origin_m().x(1.0F);
  Vec3f p;
  p.x(4.0F);
  p.y(5.0F);
  p.z(6.0F);
  d.hits_m().assign(50, p);
  d.misses_m().assign(5, p);
  EXPECT_EQ(roundTrip<PointDeltaPubSubType>(Topic::kPointDelta, d), d);
}

TEST_F(IdlRoundTrip, Telemetry) {
  Telemetry t;
  t.robot(1);
  t.incarnation(1);
  t.tick(10);
  t.stamp_ns(1000000000ULL);
  t.state(STATE_EXPLORING);
  t.x_m(1.0F);
  t.components(1234);
  t.map_digest(0xDEADBEEFCAFEF00DULL);
  t.mapping_ms(3.5F);
  t.novel_points_bytes(99999);
  t.raw_depth_bytes(123456789);
  EXPECT_EQ(roundTrip<TelemetryPubSubType>(Topic::kTelemetry, t), t);
}

// The component record is what the team's radio carries: keep it compact (closing note of
// the foundation issue quotes these numbers).
TEST(IdlSizes, ComponentIs28BytesAndDeltasGrowLinearly) {
  MapDeltaPubSubType type;
  MapDelta empty = mapDelta(0);
  MapDelta hundred = mapDelta(100);
  const std::uint32_t size0 = type.getSerializedSizeProvider(&empty)();
  const std::uint32_t size100 = type.getSerializedSizeProvider(&hundred)();
  EXPECT_EQ(size100 - size0, 100U * 28U);
  std::printf("MapDelta: %u B empty (3 origins), %u B with 100 components (%.1f B per component)\n", size0, size100,
              (size100 - size0) / 100.0);
  // Serialize for real and compare with the size provider.
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size100);
  ASSERT_TRUE(type.serialize(&hundred, &payload));
  EXPECT_EQ(payload.length, size100);
  MapDelta back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  EXPECT_EQ(back, hundred);
}

// The sizes every byte estimate uses (common/wire) are those of serialized messages.
TEST(IdlSizes, TheWireConstantsAreTheSerializedSizes) {
  MapDeltaPubSubType type;
  const auto size = [&](MapDelta d) { return type.getSerializedSizeProvider(&d)(); };
  const MapDelta base = mapDelta(10);
  MapDelta more_components = mapDelta(20);
  EXPECT_EQ(size(more_components) - size(base), 10U * wire::kComponentBytes);
  MapDelta more_origins = base;
  more_origins.origins().push_back(Vec3f{});
  EXPECT_EQ(size(more_origins) - size(base), static_cast<std::uint32_t>(wire::kOriginBytes));
  MapDelta one_batch = base;
  one_batch.support_batches().push_back(SupportBatch{});
  MapDelta batch_of_ten = one_batch;
  batch_of_ten.support_batches().back().updates().assign(10, SupportUpdate{});
  EXPECT_EQ(size(batch_of_ten) - size(one_batch), 10U * wire::kSupportBytes);
  MapDelta two_batches = one_batch;
  two_batches.support_batches().push_back(SupportBatch{});
  EXPECT_EQ(size(two_batches) - size(one_batch), static_cast<std::uint32_t>(wire::kBatchHeaderBytes));
  PointDeltaPubSubType points;
  PointDelta p;
  const std::uint32_t p0 = points.getSerializedSizeProvider(&p)();
  p.hits_m().assign(10, Vec3f{});
  EXPECT_EQ(points.getSerializedSizeProvider(&p)() - p0, 10U * wire::kPointBytes);
}

}  // namespace
}  // namespace murmur::msg
