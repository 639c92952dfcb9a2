#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "robot_agent/planning/exploration_planner.h"
#include "robot_agent/planning/view_library.h"

namespace murmur::planning {
namespace {

constexpr float kFree = 0.1F;       // below the default known-free threshold
constexpr float kOccupied = 0.98F;  // above the known-occupied threshold
constexpr double kUnknownFromX_m = 14.0;

// 16 m x 10 m x 3 m at 0.1 m: occupied floor, ceiling and side walls; known free inside,
// except (with `unknown_end`) everything at x >= 14 m, which is unknown.
GridSnapshot room(bool unknown_end) {
  GridSnapshot g = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {160, 100, 30}, kFree);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3i c = g.unlinear(i);
    const Eigen::Vector3d p = g.cellCenter_W(c);
    float& o = g.occupancy[static_cast<std::size_t>(i)];
    if (unknown_end && p.x() >= kUnknownFromX_m) o = 0.5F;
    if (c.z() == 0 || c.z() == g.dims.z() - 1 || c.y() == 0 || c.y() == g.dims.y() - 1) o = kOccupied;
    if (c.x() == 0) o = kOccupied;
  }
  return g;
}

struct Fixture {
  explicit Fixture(bool unknown_end) : grid(room(unknown_end)) { safe.update(grid); }
  GridSnapshot grid;
  SafeSet safe{SafeSet::Config{}};
  InformationReward information{ExplorationPlanner::Config::defaultInformation()};
};

LibraryView view(ViewId id, const Eigen::Vector3d& p, double yaw, double gain) { return {id, {p, yaw}, gain}; }

ViewLibraryDelta deltaFrom(std::uint16_t robot, std::uint64_t stamp_ns, std::vector<LibraryView> upsert,
                           std::vector<ViewId> removed = {}) {
  ViewLibraryDelta d;
  d.robot = robot;
  d.stamp_ns = stamp_ns;
  d.seq = 1;
  d.upsert = std::move(upsert);
  d.removed = std::move(removed);
  return d;
}

TEST(ViewLibrary, DropsViewsBelowThresholdAndViewsThatLostTheirValue) {
  Fixture f(false);  // everything known: no information anywhere
  ViewLibrary::Config c;
  c.n_budget = 4;
  ViewLibrary lib(c, 1, 0);
  const ViewId low = ViewId::make(2, 0, 1), high = ViewId::make(2, 0, 2), stale = ViewId::make(2, 0, 3);
  lib.merge(deltaFrom(2, 10, {view(low, {30, 5, 1.5}, 0, 0.5 * c.eps_view_nats),  // outside the grid
                              view(high, {30, 6, 1.5}, 0, 10.0 * c.eps_view_nats),
                              view(stale, {8, 5, 1.5}, 0, 10.0 * c.eps_view_nats)}));  // in the local map
  ASSERT_EQ(lib.size(), 3U);
  std::mt19937_64 rng(1);
  ViewLibrary::UpdateStats stats;
  const ViewLibraryDelta d = lib.update(f.grid, f.safe, f.information, 20, rng, &stats);
  EXPECT_EQ(d.removed, (std::vector<ViewId>{low, stale}));
  EXPECT_TRUE(d.upsert.empty());
  EXPECT_EQ(d.robot, 1);
  EXPECT_EQ(d.seq, 1U);
  EXPECT_EQ(stats.reevaluated, 1);
  EXPECT_EQ(stats.rejected_low, stats.sampled);
  ASSERT_EQ(lib.size(), 1U);
  EXPECT_EQ(lib.views().front().id, high);
}

TEST(ViewLibrary, AcceptsAViewOfUnknownSpaceAndRejectsItsDuplicate) {
  Fixture f(true);
  ViewLibrary lib(ViewLibrary::Config{}, 1, 0);
  const ViewPose facing_unknown{{12.0, 5.0, 1.5}, 0.0};
  const ViewLibrary::CandidateCheck first = lib.checkCandidate(f.grid, f.information, facing_unknown);
  EXPECT_TRUE(first.accepted);
  EXPECT_GT(first.gain_nats, 5.0 * lib.config().eps_view_nats);
  EXPECT_EQ(first.novelty_nats, first.gain_nats);  // nothing nearby
  // Facing the known part of the room: nothing to gain.
  const ViewLibrary::CandidateCheck away = lib.checkCandidate(f.grid, f.information, {{12.0, 5.0, 1.5}, M_PI});
  EXPECT_FALSE(away.accepted);
  EXPECT_LT(away.gain_nats, lib.config().eps_view_nats);

  lib.merge(deltaFrom(1, 5, {view(ViewId::make(1, 0, 1), facing_unknown.position_W, 0.0, first.gain_nats)}));
  const ViewLibrary::CandidateCheck dup = lib.checkCandidate(f.grid, f.information, facing_unknown);
  EXPECT_EQ(dup.nearby_views, 1);
  EXPECT_NEAR(dup.gain_nats, first.gain_nats, 1e-9);
  EXPECT_LT(dup.novelty_nats, 1e-3 * first.gain_nats);
  EXPECT_FALSE(dup.accepted);
  // A view of the same unknown wall from 3 m to the side adds less than it is worth alone.
  const ViewLibrary::CandidateCheck side = lib.checkCandidate(f.grid, f.information, {{12.0, 2.0, 1.5}, 0.0});
  EXPECT_LT(side.novelty_nats, side.gain_nats);
}

TEST(ViewLibrary, AlgorithmOnePlacesViewsThatFaceTheUnexploredRegion) {
  Fixture f(true);
  ViewLibrary::Config c;
  c.n_budget = 150;
  ViewLibrary lib(c, 3, 1);
  std::mt19937_64 rng(7);
  ViewLibrary::UpdateStats stats;
  const ViewLibraryDelta d = lib.update(f.grid, f.safe, f.information, 1000, rng, &stats);
  EXPECT_EQ(stats.sampled, c.n_budget);
  ASSERT_GE(stats.accepted, 2);
  EXPECT_GT(stats.rejected_low, stats.sampled / 2);  // most of the room is explored
  EXPECT_EQ(d.upsert.size(), static_cast<std::size_t>(stats.accepted));
  EXPECT_EQ(lib.views(), d.upsert);  // ids are increasing, like the library's order
  const double range_m = f.information.config().camera.max_range_m;
  for (const LibraryView& v : lib.views()) {
    EXPECT_EQ(v.id.robot(), 3);
    EXPECT_EQ(v.id.incarnation(), 1);
    EXPECT_GE(v.gain_nats, c.eps_view_nats);
    EXPECT_GT(v.pose.position_W.x(), kUnknownFromX_m - range_m) << v.pose.position_W.transpose();
    EXPECT_GT(std::cos(v.pose.yaw_rad), -0.3) << v.pose.yaw_rad;  // looks towards +x, broadly
  }
  // Accepted views are novel with respect to each other: no two share a pose.
  const std::vector<LibraryView> vs = lib.views();
  for (std::size_t i = 0; i < vs.size(); ++i)
    for (std::size_t j = i + 1; j < vs.size(); ++j)
      EXPECT_GT((vs[i].pose.position_W - vs[j].pose.position_W).norm() + std::abs(vs[i].pose.yaw_rad - vs[j].pose.yaw_rad),
                1e-6);
  // Same seed, same library.
  ViewLibrary again(c, 3, 1);
  std::mt19937_64 rng2(7);
  EXPECT_EQ(again.update(f.grid, f.safe, f.information, 1000, rng2).upsert, d.upsert);
}

TEST(ViewLibrary, UnchangedViewsAreNotRepublishedAndResolvedOnesAreRemoved) {
  Fixture f(true);
  ViewLibrary::Config c;
  c.n_budget = 60;
  ViewLibrary lib(c, 1, 0);
  std::mt19937_64 rng(3);
  lib.update(f.grid, f.safe, f.information, 1, rng);
  const std::size_t n = lib.size();
  ASSERT_GT(n, 0U);
  // Same grid, budget spent on re-evaluations only: same values, nothing to send.
  ViewLibrary::Config only_reevaluate = c;
  only_reevaluate.n_budget = 0;
  ViewLibrary same(only_reevaluate, 1, 0);
  for (const LibraryView& v : lib.views()) same.merge(deltaFrom(1, 1, {v}));
  ViewLibrary::UpdateStats stats;
  const ViewLibraryDelta d = same.update(f.grid, f.safe, f.information, 2, rng, &stats);
  EXPECT_EQ(stats.reevaluated, static_cast<int>(n));
  EXPECT_TRUE(d.empty());
  EXPECT_EQ(d.seq, 0U);
  // The unknown end gets explored: every view loses its value and is removed.
  const Fixture explored(false);
  const ViewLibraryDelta gone = same.update(explored.grid, explored.safe, f.information, 3, rng);
  EXPECT_EQ(gone.removed.size(), n);
  EXPECT_EQ(same.size(), 0U);
}

TEST(ViewLibrary, MergeAddsUpdatesAndRemovesExactly) {
  ViewLibrary lib(ViewLibrary::Config{}, 1, 0);
  const ViewId a = ViewId::make(2, 0, 1), b = ViewId::make(2, 0, 2);
  EXPECT_EQ(lib.merge(deltaFrom(2, 100, {view(a, {1, 2, 3}, 0.1, 10), view(b, {4, 5, 6}, 0.2, 20)})), 2);
  EXPECT_EQ(lib.merge(deltaFrom(3, 200, {view(a, {1, 2, 3}, 0.1, 7)})), 1);  // teammate re-valued a
  EXPECT_EQ(lib.find(a)->gain_nats, 7);
  EXPECT_EQ(lib.merge(deltaFrom(2, 150, {view(a, {1, 2, 3}, 0.1, 9)})), 0);  // older: ignored
  EXPECT_EQ(lib.merge(deltaFrom(2, 300, {}, {b})), 1);
  EXPECT_FALSE(lib.find(b));
  EXPECT_EQ(lib.merge(deltaFrom(2, 250, {view(b, {4, 5, 6}, 0.2, 30)})), 0);  // older than the removal
  EXPECT_EQ(lib.merge(deltaFrom(2, 300, {view(b, {4, 5, 6}, 0.2, 30)})), 0);  // same version: removal wins
  EXPECT_EQ(lib.size(), 1U);
  EXPECT_EQ(lib.records().size(), 2U);  // b's tombstone stays
}

TEST(ViewLibrary, MergeIsIdempotentAndOrderIndependent) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> id_pick(1, 10), robot_pick(1, 3), stamp_pick(1, 6), coin(0, 3);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::vector<ViewLibraryDelta> deltas;
  for (int k = 0; k < 40; ++k) {
    const auto robot = static_cast<std::uint16_t>(robot_pick(rng));
    ViewLibraryDelta d = deltaFrom(robot, static_cast<std::uint64_t>(stamp_pick(rng)) * 1000, {});
    for (int e = 0; e < 3; ++e) {
      const ViewId id = ViewId::make(static_cast<std::uint16_t>(1 + id_pick(rng) % 3), 0,
                                     static_cast<std::uint32_t>(id_pick(rng)));
      if (coin(rng) == 0) d.removed.push_back(id);
      else d.upsert.push_back(view(id, {u(rng), u(rng), u(rng)}, u(rng), u(rng)));  // same version, other content
    }
    deltas.push_back(d);
  }
  ViewLibrary reference(ViewLibrary::Config{}, 9, 0);
  for (const ViewLibraryDelta& d : deltas) reference.merge(d);
  const std::vector<ViewLibrary::Record> expected = reference.records();
  ASSERT_GT(reference.size(), 2U);
  ASSERT_LT(reference.size(), expected.size());  // some removals won
  for (const ViewLibraryDelta& d : deltas) EXPECT_EQ(reference.merge(d), 0);  // idempotent
  EXPECT_EQ(reference.records(), expected);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<ViewLibraryDelta> shuffled;
    for (const ViewLibraryDelta& d : deltas)
      for (int copies = 1 + coin(rng) % 3; copies > 0; --copies) shuffled.push_back(d);
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    ViewLibrary lib(ViewLibrary::Config{}, 9, 0);
    for (const ViewLibraryDelta& d : shuffled) lib.merge(d);
    EXPECT_EQ(lib.records(), expected) << trial;
  }
}

TEST(ViewLibrary, SpatialQueries) {
  ViewLibrary lib(ViewLibrary::Config{}, 1, 0);
  std::vector<LibraryView> vs;
  for (std::uint32_t i = 0; i < 6; ++i) vs.push_back(view(ViewId::make(1, 0, i + 1), {2.0 * i, 1, 1}, 0, 10));
  lib.merge(deltaFrom(1, 1, vs));
  const Eigen::Vector3d lo(0, 0, 0), hi(5, 5, 5);
  const std::vector<LibraryView> in = lib.viewsInBox(lo, hi);
  ASSERT_EQ(in.size(), 3U);  // x = 0, 2, 4
  const std::vector<LibraryView> out = lib.nearestOutsideBox(lo, hi, 2);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].pose.position_W.x(), 6.0);
  EXPECT_EQ(out[1].pose.position_W.x(), 8.0);
}

TEST(ViewLibrary, AViewTakenIsRemovedAndNoCandidateIsAcceptedThereAgain) {
  Fixture f(true);  // unknown beyond x = 14 m: views facing +x near it are valuable
  ViewLibrary::Config c;
  ViewLibrary lib(c, 1, 0);
  const ViewId near_id = ViewId::make(2, 0, 1), turned = ViewId::make(2, 0, 2), far_id = ViewId::make(2, 0, 3);
  const Eigen::Vector3d p(12.0, 5.0, 1.5);
  lib.merge(deltaFrom(2, 10, {view(near_id, p + Eigen::Vector3d(0.3, 0.0, 0.0), 0.2, 50.0),
                              view(turned, p, c.visit_yaw_rad + 0.3, 50.0),          // same place, facing elsewhere
                              view(far_id, p + Eigen::Vector3d(0.0, 1.0, 0.0), 0.0, 50.0)}));  // 1 m away
  // A pose whose yaw wraps around (2 pi - 0.1 is 0.1 from 0): still facing near_id's way.
  const ViewLibraryDelta taken = lib.consumeVisited({{p, 2.0 * M_PI - 0.1}}, 20);
  ASSERT_EQ(taken.removed.size(), 1U);
  EXPECT_EQ(taken.removed[0], near_id);
  EXPECT_EQ(taken.stamp_ns, 20U);
  EXPECT_GT(taken.seq, 0U);
  EXPECT_FALSE(lib.find(near_id));
  EXPECT_TRUE(lib.find(turned));
  EXPECT_TRUE(lib.find(far_id));
  EXPECT_TRUE(lib.consumeVisited({{p, 0.0}}, 30).empty());  // nothing left to take there
  EXPECT_TRUE(lib.visited({p + Eigen::Vector3d(0.3, 0.0, 0.0), 0.2}));
  EXPECT_FALSE(lib.visited({p, M_PI}));
  // A teammate's library applying the removal converges to the same records.
  ViewLibrary mate(c, 2, 0);
  mate.merge(deltaFrom(2, 10, {view(near_id, p + Eigen::Vector3d(0.3, 0.0, 0.0), 0.2, 50.0)}));
  ViewLibraryDelta sent = taken;
  mate.merge(sent);
  EXPECT_FALSE(mate.find(near_id));
}

TEST(ViewLibrary, CandidatesAtATakenPoseAreRejected) {
  Fixture f(true);
  ViewLibrary::Config c;
  c.n_budget = 400;
  c.visit_radius_m = 100.0;  // everything lies within the radius of the taken pose ...
  c.visit_yaw_rad = M_PI;    // ... facing any way
  ViewLibrary lib(c, 1, 0);
  const ViewId id = ViewId::make(2, 0, 1);
  lib.merge(deltaFrom(2, 10, {view(id, {12.0, 5.0, 1.5}, 0.0, 50.0)}));
  ASSERT_EQ(lib.consumeVisited({{{12.0, 5.0, 1.5}, 0.0}}, 20).removed.size(), 1U);
  std::mt19937_64 rng(3);
  ViewLibrary::UpdateStats stats;
  lib.update(f.grid, f.safe, f.information, 30, rng, &stats);
  EXPECT_GT(stats.rejected_visited, 0);
  EXPECT_EQ(stats.accepted, 0);
  EXPECT_EQ(lib.size(), 0U);
}

TEST(ViewLibrary, ConfigDefaultsAreValid) {
  config::Issues issues;
  ViewLibrary::Config{}.validate(issues);
  EXPECT_TRUE(issues.empty());
  ViewLibrary::Config bad;
  bad.eps_view_nats = 0.0;
  bad.n_budget = -1;
  bad.validate(issues);
  EXPECT_EQ(issues.all().size(), 2U);
}

}  // namespace
}  // namespace murmur::planning
