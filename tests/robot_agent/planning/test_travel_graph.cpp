#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "robot_agent/planning/exploration_planner.h"
#include "robot_agent/planning/safe_set.h"
#include "robot_agent/planning/travel_graph.h"

namespace murmur::planning {
namespace {

constexpr double kTol = 1e-4;  // float edge lengths

// Places every `step_m` along the polyline `corners`, as one trail.
void addPolyline(TravelGraph& g, std::uint32_t trail, const std::vector<Eigen::Vector3d>& corners, double step_m,
                 std::uint64_t first_order = 0) {
  std::uint64_t order = first_order;
  for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
    const double length = (corners[i + 1] - corners[i]).norm();
    const int n = static_cast<int>(std::ceil(length / step_m));
    for (int k = 0; k < n; ++k) g.addPlace(trail, order++, corners[i] + (corners[i + 1] - corners[i]) * (double(k) / n));
  }
  g.addPlace(trail, order, corners.back());
}

double solvedAt(TravelGraph& g, const Eigen::Vector3d& target, const Eigen::Vector3d& at) {
  const std::vector<TravelGraph::Target> targets{{1, target}};
  g.solve(targets, {false});
  return g.distanceAt(g.nodeAt(at));
}

TEST(TravelGraph, TravelAlongATrailIsItsLengthFromTheAttachedEnd) {
  TravelGraph g(TravelGraph::Config{});
  // An L: 10 m along x, then 10 m along y (places 0.2 m apart, as a robot's trail).
  addPolyline(g, 7, {{0, 0, 1}, {10, 0, 1}, {10, 10, 1}}, 0.2);
  const TravelGraph::Config& c = g.config();
  // A target 1 m beyond the L's end attaches at attach_scale x 1 m; the start is 20 m of trail away.
  const double d = solvedAt(g, {10, 11, 1}, {0, 0, 1});
  // Places closer than link_m join across the corner, shortening it by less than link_m.
  EXPECT_LE(d, c.attach_scale * 1.0 + 20.0 + kTol);
  EXPECT_GE(d, c.attach_scale * 1.0 + 20.0 - c.link_m);
  // The straight line is 14.9 m: the roadmap does not cut the corner.
}

TEST(TravelGraph, ATargetsPenaltyAddsToEveryPathToIt) {
  TravelGraph g(TravelGraph::Config{});
  addPolyline(g, 7, {{0, 0, 1}, {20, 0, 1}}, 0.2);
  const Eigen::Vector3d start(5, 0, 1);
  // Two targets at the trail's ends: the near one (5 m) wins without penalties; with 10 m on
  // it (a view worth little), the far one (15 m) is the nearer by 0.
  const std::vector<TravelGraph::Target> plain{{1, {0, 0, 1}}, {2, {20, 0, 1}}};
  g.solve(plain, {false, false});
  const double near_plain = g.distanceAt(g.nodeAt(start));
  EXPECT_NEAR(near_plain, 5.0, 0.3);
  const std::vector<TravelGraph::Target> penalised{{1, {0, 0, 1}, 12.0}, {2, {20, 0, 1}}};
  g.solve(penalised, {false, false});
  EXPECT_NEAR(g.distanceAt(g.nodeAt(start)), 15.0, 0.3);
  EXPECT_NEAR(g.distanceAt(g.nodeAt({0, 0, 1})), 12.0 + (near_plain - 5.0), 0.3);  // at the penalised one itself
}

TEST(TravelGraph, PlacesArrivingOutOfOrderChainAsInOrder) {
  std::vector<Eigen::Vector3d> places;
  for (int i = 0; i <= 40; ++i) places.push_back({0.2 * i, std::sin(0.3 * i), 1.0});
  TravelGraph in_order(TravelGraph::Config{}), shuffled(TravelGraph::Config{});
  for (std::size_t i = 0; i < places.size(); ++i) in_order.addPlace(3, i, places[i]);
  std::vector<std::size_t> order(places.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::mt19937 rng(4);
  std::shuffle(order.begin(), order.end(), rng);
  for (const std::size_t i : order) shuffled.addPlace(3, i, places[i]);
  const Eigen::Vector3d target = places.back() + Eigen::Vector3d(0.5, 0, 0);
  double trail_m = 0.0;
  for (std::size_t i = 1; i < places.size(); ++i) trail_m += (places[i] - places[i - 1]).norm();
  const double straight_m = (target - places.front()).norm();
  // A node stands at the first place of its cube, so the order moves nodes within their cubes
  // and changes which places join; either way the travel lies between the straight line and
  // the trail (plus the attachment).
  for (TravelGraph* g : {&in_order, &shuffled}) {
    const double d = solvedAt(*g, target, places.front());
    EXPECT_GE(d, straight_m);
    EXPECT_LE(d, trail_m + g->config().attach_scale * 0.5 + kTol);
  }
}

TEST(TravelGraph, TrailsJoinWhereBodiesMetAndNotAcrossAWall) {
  TravelGraph g(TravelGraph::Config{});
  // Two trails along x, 0.6 m apart (bodies on either side of a thin wall), and a third that
  // crosses the first at x = 5.
  addPolyline(g, 1, {{0, 0, 1}, {10, 0, 1}}, 0.2);
  addPolyline(g, 2, {{0, 0.6, 1}, {10, 0.6, 1}}, 0.2);
  addPolyline(g, 3, {{5, -5, 1}, {5, -0.1, 1}}, 0.2);
  const std::vector<TravelGraph::Target> beyond{{1, {10.5, 0.6, 1}}};  // attaches to trail 2's end (and trail 1's)
  g.solve(beyond, {false});
  // Trail 3 reaches the target through trail 1 only.
  const double from3 = g.distanceAt(g.nodeAt({5, -5, 1}));
  EXPECT_TRUE(std::isfinite(from3));
  EXPECT_GT(from3, 4.9 + 5.0);  // down trail 3, then along trail 1 to its end
  // A target by trail 2's start only: trail 1 cannot reach it through the wall.
  const std::vector<TravelGraph::Target> wall_side{{2, {-0.6, 0.9, 1}}};
  g.solve(wall_side, {false});
  // It attaches to the nearest nodes of either trail (within attach_m), so trail 1 reaches it
  // by its own start; but no edge joins the two trails.
  for (int n = 0; n < g.nodeCount(); ++n)
    for (const auto& [m, length] : g.neighbours(n)) {
      const bool n_on_2 = std::abs(g.position(n).y() - 0.6) < 1e-9, m_on_2 = std::abs(g.position(m).y() - 0.6) < 1e-9;
      EXPECT_EQ(n_on_2, m_on_2) << "an edge across the wall";
      (void)length;
    }
}

// A grid with a wall across x = 2 m (y < 3 m), free elsewhere: the way round it is through y > 3 m.
GridSnapshot wallGrid() {
  GridSnapshot grid = GridSnapshot::filled({0, 0, 0}, 0.1, {40, 40, 20}, 0.1F);
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 30; ++j) grid.occupancy[static_cast<std::size_t>(grid.linear({20, j, k}))] = 0.9F;
  return grid;
}

TEST(TravelGraph, SightLinksAndVerifiedTargetsNeverCrossWhatTheSafeSetHolds) {
  const GridSnapshot grid = wallGrid();
  SafeSet safe(SafeSet::Config{});
  safe.update(grid);
  TravelGraph g(TravelGraph::Config{});
  g.addPlace(1, 0, {1.0, 1.0, 1.0});  // left of the wall
  g.addPlace(2, 0, {3.0, 1.0, 1.0});  // right of it, 2 m away
  g.addPlace(3, 0, {1.0, 3.6, 1.0});  // left, past the wall's end
  EXPECT_EQ(g.linkInSight({1.0, 1.0, 1.0}, safe), 1);  // sees (1, 3.6) only
  ASSERT_EQ(g.neighbours(g.nodeAt({1, 1, 1})).size(), 1U);
  EXPECT_EQ(g.neighbours(g.nodeAt({1, 1, 1}))[0].first, g.nodeAt({1.0, 3.6, 1.0}));
  // A target right of the wall verifies against the node beside it and not through the wall.
  const std::vector<TravelGraph::Target> t{{9, {3.0, 1.5, 1.0}}};
  g.verify(t, safe);
  g.solve(t, {true});  // inside the grid: only verified links count
  EXPECT_NEAR(g.distanceAt(g.nodeAt({3, 1, 1})), 0.5, kTol);
  EXPECT_TRUE(std::isinf(g.distanceAt(g.nodeAt({1, 1, 1}))));
}

TEST(TravelGraph, SightLinksReachATeammatesTrailBesideTheOwnOne) {
  GridSnapshot grid = GridSnapshot::filled({0, -2, 0}, 0.1, {100, 40, 20}, 0.1F);
  SafeSet safe(SafeSet::Config{});
  safe.update(grid);
  TravelGraph g(TravelGraph::Config{});
  addPolyline(g, 1, {{0.5, 0.0, 1.0}, {9.5, 0.0, 1.0}}, 0.05);   // the own trail, dense
  addPolyline(g, 2, {{0.5, 1.5, 1.0}, {9.5, 1.5, 1.0}}, 0.2);    // a teammate's, 1.5 m beside it
  const Eigen::Vector3d here(5.0, 0.0, 1.0);
  // Far more than max_sight_tries own nodes lie nearer than the teammate's trail.
  g.linkInSight(here, safe);
  bool joined = false;
  for (const auto& [n, length] : g.neighbours(g.nodeAt(here))) joined = joined || std::abs(g.position(n).y() - 1.5) < 1e-9;
  EXPECT_TRUE(joined);
}

TEST(TravelGraph, TargetsATeammateIsNearerToCountFarther) {
  TravelGraph g(TravelGraph::Config{});
  // One corridor along x from 0 to 20 m: the robot's trail from 0 to 8 m, a teammate's from 20
  // down to 12 m (its latest place at 12 m).
  addPolyline(g, TravelGraph::kOwnTrail, {{0.0, 0.0, 1.0}, {8.0, 0.0, 1.0}}, 0.2);
  addPolyline(g, 2 << 16 | 1, {{20.0, 0.0, 1.0}, {12.0, 0.0, 1.0}}, 0.2);
  addPolyline(g, 9, {{8.0, 0.0, 1.0}, {12.0, 0.0, 1.0}}, 0.2);  // someone flew the gap between
  EXPECT_EQ(g.claim({8.0, 0.0, 1.0}), 2);  // trail 9 counts as a teammate too
  const double penalty = g.config().claim_penalty_m;
  // A view by the corridor's start is the robot's; one by its end the teammate's.
  const std::vector<TravelGraph::Target> ends{{1, {-0.5, 0.0, 1.0}}, {2, {20.5, 0.0, 1.0}}};
  g.solve(std::span(ends).first(1), {false});
  const double to_start = g.distanceAt(g.nodeAt({8.0, 0.0, 1.0}));
  g.solve(std::span(ends).last(1), {false});
  const double to_end = g.distanceAt(g.nodeAt({8.0, 0.0, 1.0}));
  EXPECT_NEAR(to_start, 8.0 + g.config().attach_scale * 0.5, 0.3);
  EXPECT_NEAR(to_end, 12.0 + g.config().attach_scale * 0.5 + penalty, 0.3);
  // Without teammates' claims the far view is just farther.
  TravelGraph::Config off;
  off.claim_penalty_m = 0.0;
  TravelGraph plain(off);
  addPolyline(plain, TravelGraph::kOwnTrail, {{0.0, 0.0, 1.0}, {20.0, 0.0, 1.0}}, 0.2);
  EXPECT_EQ(plain.claim({8.0, 0.0, 1.0}), 0);
  plain.solve(std::span(ends).last(1), {false});
  EXPECT_NEAR(plain.distanceAt(plain.nodeAt({8.0, 0.0, 1.0})), 12.0 + off.attach_scale * 0.5, 0.3);
}

TEST(TravelGraph, ConfigRejectsNodesThatCouldJoinBothSidesOfAWall) {
  TravelGraph::Config c;
  config::Issues ok;
  c.validate(ok);
  EXPECT_TRUE(ok.empty());
  c.node_spacing_m = 0.5;
  config::Issues bad;
  c.validate(bad);
  EXPECT_FALSE(bad.empty());
}

}  // namespace
}  // namespace murmur::planning
