#include <gtest/gtest.h>

#include <random>

#include "idl/map_deltaPubSubTypes.h"
#include "robot_agent/dds/map_delta_codec.h"
#include "robot_agent/mapping/pipeline/component_quantizer.h"

namespace murmur::robot_agent {
namespace {

using mapping::ComponentId;
using mapping::GaussianComponent;

GaussianComponent randomComponent(std::mt19937& rng, std::uint32_t counter, const Eigen::Vector3f& origin) {
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  GaussianComponent c;
  c.id = ComponentId::make(2, 3, counter);
  c.support = 100.0F + 50.0F * (u(rng) + 1.0F);
  c.origin_W = origin;
  c.mean_W = origin + Eigen::Vector3f(8.0F * u(rng), 8.0F * u(rng), 2.0F * u(rng));
  const Eigen::Matrix3f A = Eigen::Matrix3f::Random() * 0.2F;
  c.covariance = A * A.transpose() + Eigen::Matrix3f::Identity() * 1e-3F;
  c.in_range = (counter % 3) != 0;
  return *mapping::component_quantizer::snap(c);
}

sharing::TeamDelta sampleDelta() {
  std::mt19937 rng(7);
  sharing::TeamDelta d;
  d.sender = 2;
  d.incarnation = 3;
  d.seq = 11;
  d.stamp_ns = 5000000000ULL;
  for (std::uint32_t i = 1; i <= 100; ++i)
    d.added.push_back(randomComponent(rng, i, Eigen::Vector3f(static_cast<float>(i / 40), -3.0F, 1.5F)));
  d.supports.push_back({ComponentId::make(1, 1, 44), 171.5F});
  d.supports.push_back({ComponentId::make(2, 3, 7), 300.0F});
  d.supports.push_back({ComponentId::make(1, 1, 45), 12.0F});
  return d;
}

TEST(MapDeltaCodec, RoundTripIsBitExactForSnappedComponents) {
  const sharing::TeamDelta d = sampleDelta();
  const std::optional<msg::MapDelta> m = MapDeltaCodec::encode(d);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->origins().size(), 3U) << "components of one frame share one origin";
  EXPECT_EQ(m->support_batches().size(), 2U) << "supports grouped by owner";
  const DecodedDelta back = MapDeltaCodec::decode(*m);
  EXPECT_EQ(back.undecodable, 0U);
  ASSERT_EQ(back.delta.added.size(), d.added.size());
  for (std::size_t i = 0; i < d.added.size(); ++i) {
    const GaussianComponent& a = d.added[i];
    const GaussianComponent& b = back.delta.added[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.support, b.support);
    EXPECT_EQ(a.mean_W, b.mean_W) << "component " << i;
    EXPECT_EQ(a.covariance, b.covariance) << "component " << i;
    EXPECT_EQ(a.origin_W, b.origin_W);
    EXPECT_EQ(a.in_range, b.in_range);
  }
  ASSERT_EQ(back.delta.supports.size(), 3U);
  for (const sharing::SupportChange& s : d.supports) {
    bool found = false;
    for (const sharing::SupportChange& t : back.delta.supports) found = found || (t.id == s.id && t.support == s.support);
    EXPECT_TRUE(found) << s.id.value;
  }
}

TEST(MapDeltaCodec, WireSizeIs28BytesPerComponent) {
  msg::MapDeltaPubSubType type;
  sharing::TeamDelta d = sampleDelta();
  d.supports.clear();
  msg::MapDelta full = *MapDeltaCodec::encode(d);
  d.added.resize(1);
  msg::MapDelta one = *MapDeltaCodec::encode(d);
  const double per_component =
      (type.getSerializedSizeProvider(&full)() - type.getSerializedSizeProvider(&one)() - 2 * 12.0) / 99.0;
  EXPECT_NEAR(per_component, 28.0, 1e-9);
}

TEST(MapDeltaCodec, BadRecordsAreSkippedAndCounted) {
  msg::MapDelta m = *MapDeltaCodec::encode(sampleDelta());
  m.added()[0].origin(200);                       // no such origin
  m.added()[1].chol_f16()[0] = 0x7C00;            // +infinity
  m.added()[2].chol_f16() = {0, 0, 0, 0, 0, 0};   // singular
  m.added()[3].support(std::numeric_limits<float>::quiet_NaN());
  const DecodedDelta back = MapDeltaCodec::decode(m);
  EXPECT_EQ(back.undecodable, 4U);
  EXPECT_EQ(back.delta.added.size(), 96U);
  EXPECT_FALSE(back.first_problem.empty());
}

TEST(MapDeltaCodec, TooManyOriginsIsRefusedNotTruncated) {
  sharing::TeamDelta d;
  d.sender = 1;
  std::mt19937 rng(1);
  for (std::uint32_t i = 1; i <= 256; ++i) d.added.push_back(randomComponent(rng, i, Eigen::Vector3f(static_cast<float>(i), 0, 0)));
  EXPECT_FALSE(MapDeltaCodec::encode(d));
}

}  // namespace
}  // namespace murmur::robot_agent
