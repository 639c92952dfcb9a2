#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "idl/map_deltaPubSubTypes.h"
#include "common/wire/map_wire.h"
#include "monitor/dds/team_decoding.h"
#include "tests/monitor/dds/map_delta_samples.h"

namespace murmur::monitor {
namespace {

constexpr double kHalfRelTol = 1e-3;  // half precision: 11-bit significand

std::uint16_t floatToHalf(float f) {
  // Oracle for normal numbers only (the test values): round to nearest on the 10-bit mantissa.
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  const std::uint32_t sign = (bits >> 16) & 0x8000U;
  const int exponent = static_cast<int>((bits >> 23) & 0xFFU) - 127 + 15;
  const std::uint32_t mantissa = (bits & 0x7FFFFFU) + 0x1000U;
  return static_cast<std::uint16_t>(sign | (static_cast<std::uint32_t>(exponent) << 10) | (mantissa >> 13));
}

TEST(TeamDecoding, HalfFloatsRoundTrip) {
  for (float v : {0.5F, 0.1F, -0.25F, 0.0123F, 1.75F}) EXPECT_NEAR(wire::decodeHalf(floatToHalf(v)), v, std::abs(v) * kHalfRelTol);
  EXPECT_EQ(wire::decodeHalf(0), 0.0F);
  EXPECT_TRUE(std::isinf(wire::decodeHalf(0x7C00)));
}

TEST(TeamDecoding, ComponentMeanAndCovarianceFromTheWireFields) {
  msg::MapDelta d;
  d.robot(2);
  d.incarnation(3);
  msg::Vec3f origin;
  origin.x(10.0F);
  origin.y(-5.0F);
  origin.z(1.0F);
  d.origins().push_back(origin);
  msg::GmmComponent c;
  c.counter(7);
  c.mean_mm({1000, -2000, 500});
  // L = diag(0.5, 0.1, 0.25) with L10 = 0.1: Sigma_xy = [[0.25, 0.05], [0.05, 0.02]].
  c.chol_f16({floatToHalf(0.5F), floatToHalf(0.1F), floatToHalf(0.1F), 0, 0, floatToHalf(0.25F)});
  c.origin(0);
  c.flags(1);
  d.added().push_back(c);
  msg::GmmComponent bad = c;
  bad.origin(5);  // no such origin: skipped
  d.added().push_back(bad);

  const std::vector<MapEllipse> e = ellipsesOf(d);
  ASSERT_EQ(e.size(), 1U);
  EXPECT_EQ(e[0].id, (2ULL << 48) | (3ULL << 32) | 7ULL);
  EXPECT_EQ(e[0].robot, 2);
  EXPECT_TRUE(e[0].in_range);
  EXPECT_NEAR(e[0].mean_W.x(), 11.0, 1e-6);
  EXPECT_NEAR(e[0].mean_W.y(), -7.0, 1e-6);
  EXPECT_NEAR(e[0].mean_W.z(), 1.5, 1e-6);
  EXPECT_NEAR(e[0].cov_W(0, 0), 0.25, 0.25 * 2 * kHalfRelTol);
  EXPECT_NEAR(e[0].cov_W(0, 1), 0.05, 0.05 * 2 * kHalfRelTol);
  EXPECT_NEAR(e[0].cov_W(1, 1), 0.02, 0.02 * 2 * kHalfRelTol);
  EXPECT_NEAR(e[0].cov_W(2, 2), 0.0625, 0.0625 * 2 * kHalfRelTol);

  // A catch-up delta returns robot 5's own components (incarnation 1) through robot 2.
  d.owner_robot(5);
  d.owner_incarnation(1);
  const std::vector<MapEllipse> returned = ellipsesOf(d);
  ASSERT_EQ(returned.size(), 1U);
  EXPECT_EQ(returned[0].id, (5ULL << 48) | (1ULL << 32) | 7ULL);
  EXPECT_EQ(returned[0].robot, 5);
}

/// Oracle: the bytes Fast DDS's type support really serializes (encapsulation included).
std::uint32_t serializedLength(msg::MapDelta d) {
  msg::MapDeltaPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(1 << 20);
  EXPECT_TRUE(type.serialize(&d, &payload));
  return payload.length;
}

TEST(TeamDecoding, MapDeltaSplitIntoComponentsAndSupportsExactly) {
  const std::vector<testing::DeltaShape> shapes = {
      {1, 3, {}}, {2, 5, {4, 1}}, {0, 0, {7}}, {0, 0, {}}, {3, 1, {0}}, {1, 250, {100, 3, 60}}, {0, 0, {2, 2, 2}}};
  for (const testing::DeltaShape& shape : shapes) {
    const msg::MapDelta d = testing::makeMapDelta(2, 9, shape);
    const MapDeltaBytes got = mapDeltaBytes(d);
    const testing::ExpectedBytes want = testing::expectedBytes(shape);
    SCOPED_TRACE(::testing::Message() << shape.origins << " origins, " << shape.components << " components, "
                                      << shape.batch_updates.size() << " batches");
    EXPECT_EQ(got.total, serializedLength(d));  // the size the monitor's reader reports
    EXPECT_EQ(got.total, want.total);
    EXPECT_EQ(got.components, want.components);
    EXPECT_EQ(got.supports, want.supports);
    EXPECT_EQ(got.components + got.supports, got.total);
    if (!d.added().empty() && !d.support_batches().empty()) {
      // The supports part is what the batches add to an otherwise equal delta, plus the
      // sequence's 4-byte length (its offset is 4-aligned: no padding).
      msg::MapDelta without = d;
      without.support_batches().clear();
      EXPECT_EQ(got.supports, serializedLength(d) - serializedLength(without) + 4U);
    }
  }
}

TEST(TeamDecoding, ViewsAndTelemetry) {
  msg::ViewDelta d;
  d.robot(4);
  msg::View v;
  v.id(99);
  v.x_m(1.0F);
  v.y_m(2.0F);
  v.z_m(3.0F);
  v.yaw_rad(0.5F);
  v.gain_bits(12.0F);
  d.upsert().push_back(v);
  v.x_m(NAN);
  d.upsert().push_back(v);
  d.removed().push_back(42);
  const ViewChanges changes = viewChangesOf(d);
  ASSERT_EQ(changes.upsert.size(), 1U);
  EXPECT_EQ(changes.upsert[0].robot, 4);
  EXPECT_EQ(changes.removed, std::vector<std::uint64_t>{42});

  msg::Telemetry t;
  t.robot(3);
  t.stamp_ns(2500000000ULL);
  t.state(msg::STATE_EXPLORING);
  t.components(120);
  t.novel_points_bytes(9000);
  const RobotStatus s = statusOf(t);
  EXPECT_EQ(s.robot, 3);
  EXPECT_DOUBLE_EQ(s.stamp_s, 2.5);
  EXPECT_EQ(s.state, "exploring");
  EXPECT_EQ(s.components, 120U);
  EXPECT_EQ(s.novel_points_bytes, 9000U);
}

}  // namespace
}  // namespace murmur::monitor
