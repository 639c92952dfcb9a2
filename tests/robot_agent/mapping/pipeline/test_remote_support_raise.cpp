// A teammate's support raise carries evidence the receiver's grid has not seen: tracing the
// beams the raise adds must leave the grid as a fresh trace at the new support: exactly when
// beams are traced one by one (mc.surface_core_sigma 0), and up to the cells whose misses came
// before the raise's new hits with hits-first tracing (the default; McRayTracer).
#include <vector>

#include <gtest/gtest.h>

#include "robot_agent/mapping/pipeline/solo_map.h"

namespace murmur::mapping {
namespace {

constexpr std::uint64_t kSeed = 7;

FrameMapper::Config smallGrid(float surface_core_sigma) {
  FrameMapper::Config c;
  c.mc.surface_core_sigma = surface_core_sigma;
  c.grid.size_x_cells = 80;
  c.grid.size_y_cells = 60;
  c.grid.size_z_cells = 30;
  return c;
}

/// A wall patch 2-3 m ahead of the sensor, as a teammate would have fitted it.
GaussianComponent wallPatch(std::uint32_t counter, float y_m, float support) {
  GaussianComponent c;
  c.id = ComponentId::make(2, 1, counter);
  c.support = support;
  c.origin_W = Eigen::Vector3f(0.0F, 0.0F, 1.5F);
  c.mean_W = Eigen::Vector3f(2.5F, y_m, 1.5F);
  c.covariance = Eigen::Vector3f(0.0004F, 0.09F, 0.09F).asDiagonal();
  return c;
}

/// Number of cells of the box whose stored log-odds differ between the two grids.
long long differingCells(const OccupancyGrid& a, const OccupancyGrid& b) {
  long long n = 0;
  const geometry::CellBox& box = a.box();
  for (int z = box.min.z(); z < box.max.z(); ++z)
    for (int y = box.min.y(); y < box.max.y(); ++y)
      for (int x = box.min.x(); x < box.max.x(); ++x) n += a.rawLogOdds({x, y, z}) != b.rawLogOdds({x, y, z}) ? 1 : 0;
  return n;
}

SoloMap receiverAt(const Eigen::Vector3d& centre_W, float surface_core_sigma = 0.0F) {
  SoloMap m(smallGrid(surface_core_sigma), 1, 1);
  m.slideTo(centre_W, kSeed);
  return m;
}

TEST(RemoteSupportRaise, BeamByBeamTracesTheBeamsTheRaiseAddsSoTheGridEqualsAFreshTrace) {
  const Eigen::Vector3d centre(1.0, 0.0, 1.5);
  const std::vector<GaussianComponent> final_supports{wallPatch(1, -0.5F, 300.0F), wallPatch(2, 0.6F, 180.0F)};
  std::vector<GaussianComponent> first_supports = final_supports;
  for (GaussianComponent& c : first_supports) c.support = 12.0F;

  SoloMap fresh = receiverAt(centre);
  fresh.insert(final_supports, kSeed);
  SoloMap raised = receiverAt(centre);
  raised.insert(first_supports, kSeed);
  SoloMap set_only = receiverAt(centre);
  set_only.insert(first_supports, kSeed);
  for (const GaussianComponent& c : final_supports) {
    ASSERT_TRUE(raised.raiseSupport(c.id, c.support, kSeed));
    ASSERT_TRUE(set_only.setSupport(c.id, c.support));
  }
  // The fixed-point log-odds add exactly and no cell reaches a clamp here: bit-identical.
  EXPECT_EQ(differingCells(raised.grid(), fresh.grid()), 0);
  EXPECT_EQ(raised.grid().observedCellCount(), fresh.grid().observedCellCount());
  // Setting the support alone (the old behaviour) leaves most of the teammate's evidence out.
  EXPECT_GT(differingCells(set_only.grid(), fresh.grid()), 100);
  EXPECT_LT(set_only.grid().observedCellCount(), fresh.grid().observedCellCount());
  for (const GaussianComponent& c : final_supports) EXPECT_EQ(raised.store().find(c.id)->component.support, c.support);
}

TEST(RemoteSupportRaise, BeamByBeamStepwiseRaisesEqualOneRaise) {
  const Eigen::Vector3d centre(1.0, 0.0, 1.5);
  const GaussianComponent c = wallPatch(3, 0.0F, 5.0F);
  SoloMap once = receiverAt(centre);
  once.insert(std::vector<GaussianComponent>{c}, kSeed);
  SoloMap steps = receiverAt(centre);
  steps.insert(std::vector<GaussianComponent>{c}, kSeed);
  ASSERT_TRUE(once.raiseSupport(c.id, 240.0F, kSeed));
  for (const float s : {17.5F, 60.0F, 60.0F, 239.2F, 240.0F}) ASSERT_TRUE(steps.raiseSupport(c.id, s, kSeed));
  EXPECT_EQ(differingCells(steps.grid(), once.grid()), 0);
}

// Hits first: the misses the first beams gave to cells that only the raise's samples hit stay,
// so a few cells differ from a fresh trace (measured 6 of the box and 12 for the stepwise
// raises), against hundreds when the raise traces nothing.
TEST(RemoteSupportRaise, HitsFirstRaisesComeCloseToAFreshTrace) {
  constexpr long long kMaxDiffering = 30;
  constexpr float kHitsFirst = 1.0F;
  const Eigen::Vector3d centre(1.0, 0.0, 1.5);
  const std::vector<GaussianComponent> final_supports{wallPatch(1, -0.5F, 300.0F), wallPatch(2, 0.6F, 180.0F)};
  std::vector<GaussianComponent> first_supports = final_supports;
  for (GaussianComponent& c : first_supports) c.support = 12.0F;
  SoloMap fresh = receiverAt(centre, kHitsFirst);
  fresh.insert(final_supports, kSeed);
  SoloMap raised = receiverAt(centre, kHitsFirst);
  raised.insert(first_supports, kSeed);
  SoloMap set_only = receiverAt(centre, kHitsFirst);
  set_only.insert(first_supports, kSeed);
  for (const GaussianComponent& c : final_supports) {
    ASSERT_TRUE(raised.raiseSupport(c.id, c.support, kSeed));
    ASSERT_TRUE(set_only.setSupport(c.id, c.support));
  }
  EXPECT_LE(differingCells(raised.grid(), fresh.grid()), kMaxDiffering);
  EXPECT_GT(differingCells(set_only.grid(), fresh.grid()), 100);

  const GaussianComponent c = wallPatch(3, 0.0F, 5.0F);
  SoloMap once = receiverAt(centre, kHitsFirst);
  once.insert(std::vector<GaussianComponent>{c}, kSeed);
  SoloMap steps = receiverAt(centre, kHitsFirst);
  steps.insert(std::vector<GaussianComponent>{c}, kSeed);
  ASSERT_TRUE(once.raiseSupport(c.id, 240.0F, kSeed));
  for (const float s : {17.5F, 60.0F, 60.0F, 239.2F, 240.0F}) ASSERT_TRUE(steps.raiseSupport(c.id, s, kSeed));
  EXPECT_LE(differingCells(steps.grid(), once.grid()), kMaxDiffering);
}

TEST(RemoteSupportRaise, LowerSupportsAndComponentsAwayFromTheBoxTraceNothing) {
  SoloMap m = receiverAt({1.0, 0.0, 1.5});
  GaussianComponent far = wallPatch(4, 0.0F, 10.0F);
  far.origin_W += Eigen::Vector3f(40.0F, 0.0F, 0.0F);
  far.mean_W += Eigen::Vector3f(40.0F, 0.0F, 0.0F);
  const GaussianComponent near = wallPatch(5, 0.0F, 100.0F);
  m.insert(std::vector<GaussianComponent>{far, near}, kSeed);
  const long long observed = m.grid().observedCellCount();
  const double entropy = m.grid().totalEntropyBits();
  EXPECT_TRUE(m.raiseSupport(far.id, 500.0F, kSeed));   // beams never meet the box
  EXPECT_TRUE(m.raiseSupport(near.id, 40.0F, kSeed));   // lowered: nothing to add
  EXPECT_EQ(m.grid().observedCellCount(), observed);
  EXPECT_EQ(m.grid().totalEntropyBits(), entropy);
  EXPECT_EQ(m.store().find(far.id)->component.support, 500.0F);
  EXPECT_EQ(m.store().find(near.id)->component.support, 40.0F);
  EXPECT_FALSE(m.raiseSupport(ComponentId::make(3, 1, 99), 10.0F, kSeed));  // unknown id
  EXPECT_FALSE(m.raiseSupport(near.id, -1.0F, kSeed));                      // invalid support
}

}  // namespace
}  // namespace murmur::mapping
