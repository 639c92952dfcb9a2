#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "robot_agent/planning/exploration_problem.h"
#include "robot_agent/planning/mcts.h"

namespace murmur::planning {
namespace {

constexpr double kRestTol = 1e-9;

static_assert(MctsProblem<ExplorationProblem>);

// 8 m x 8 m x 3 m at 0.1 m: known free within 3 m (x, y) of the centre, unknown elsewhere;
// with `corridor`, the free space also reaches the +x face.
GridSnapshot arena(bool corridor = false) {
  GridSnapshot g = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {80, 80, 30}, 0.5F);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d c = g.cellCenter_W(g.unlinear(i));
    const bool in_x = std::abs(c.x() - 4.0) < 3.0 || (corridor && c.x() > 4.0);
    if (in_x && std::abs(c.y() - 4.0) < 3.0 && c.z() > 0.2 && c.z() < 2.8)
      g.occupancy[static_cast<std::size_t>(i)] = 0.05F;
  }
  return g;
}

struct Fixture {
  explicit Fixture(bool corridor = false) : grid(arena(corridor)) { safe.update(grid); }
  GridSnapshot grid;
  MotionPrimitiveLibrary primitives{MotionPrimitiveLibrary::Config{}};
  SafeSet safe{SafeSet::Config{}};
  InformationReward information{[] {
    InformationReward::Config c;
    c.camera.beam_stride_px = 32;
    return c;
  }()};
  DistanceField distance{DistanceField::Config{}};
};

TEST(ExplorationProblem, PlansASafeTrajectoryThatEndsAtRest) {
  Fixture f;
  ExplorationProblem problem(ExplorationProblem::Config{}, f.grid, f.primitives, f.safe, f.information, nullptr);
  const motion::FlatState start = restState({4.0, 4.0, 1.5}, 0.3);
  Mcts::Config mc;
  const auto result = Mcts(mc).plan(problem, start, TerminationCondition(300), 5);
  ASSERT_EQ(result.status, PlanStatus::kPlanned);
  EXPECT_GT(result.reward, 0.0);
  const auto traj = problem.trajectory(2.0, start, result.actions);
  ASSERT_TRUE(traj);
  EXPECT_EQ(static_cast<int>(traj->segments().size()), mc.horizon);
  EXPECT_TRUE(f.safe.isSafe(*traj));
  const motion::FlatState end = *traj->evaluate(traj->endTime());
  EXPECT_LT(end.velocity_mps.norm(), kRestTol);
  EXPECT_LT((end.position_m - result.states.back().position_m).norm(), kRestTol);
  EXPECT_NEAR(problem.reward(result.states), result.reward, 1e-9 * result.reward);
}

TEST(ExplorationProblem, DistanceRewardDrawsThePlanTowardsAViewOutsideTheGrid) {
  Fixture f(true);
  const std::vector<Eigen::Vector3d> views{{20.0, 4.0, 1.5}};  // far beyond the +x face
  f.distance.compute(f.grid, f.safe.safeMask(), views);
  const motion::FlatState start = restState({4.0, 4.0, 1.5}, M_PI / 2);  // facing sideways
  ExplorationProblem::Config pc;
  pc.alpha = 1000.0;  // distance dominates
  ExplorationProblem problem(pc, f.grid, f.primitives, f.safe, f.information, &f.distance);
  const auto result = Mcts(Mcts::Config{}).plan(problem, start, TerminationCondition(300), 9);
  ASSERT_EQ(result.status, PlanStatus::kPlanned);
  EXPECT_LT(f.distance.distance_m(result.states.back().position_m), f.distance.distance_m(start.position_m) - 0.3);
  EXPECT_GT(result.states.back().position_m.x(), start.position_m.x() + 0.3);
}

// Receding horizon: execute the first primitive of each plan, replan from its end state (still
// moving); the executed path stays continuous and safe, and every plan ends at rest.
TEST(ExplorationProblem, RecedingHorizonLoopStaysContinuousAndSafe) {
  Fixture f;
  motion::FlatState state = restState({4.0, 4.0, 1.5}, 0.0);
  std::vector<motion::PolySegment> executed;
  for (int replan = 0; replan < 6; ++replan) {
    ExplorationProblem problem(ExplorationProblem::Config{}, f.grid, f.primitives, f.safe, f.information, nullptr);
    const auto result = Mcts(Mcts::Config{}).plan(problem, state, TerminationCondition(150), 40 + replan);
    ASSERT_EQ(result.status, PlanStatus::kPlanned) << "replan " << replan;
    const auto plan = problem.trajectory(0.0, state, result.actions);
    ASSERT_TRUE(plan);
    ASSERT_TRUE(f.safe.isSafe(*plan));
    EXPECT_LT(plan->evaluate(plan->endTime())->velocity_mps.norm(), kRestTol);
    const motion::PolySegment& first = plan->segments().front();
    const motion::FlatState begin = first.evaluate(0.0);
    EXPECT_LT((begin.position_m - state.position_m).norm(), kRestTol);
    EXPECT_LT((begin.velocity_mps - state.velocity_mps).norm(), kRestTol);
    EXPECT_LT((begin.acceleration_mps2 - state.acceleration_mps2).norm(), kRestTol);
    executed.push_back(first);
    state = first.evaluate(first.duration_s);
  }
  EXPECT_TRUE(f.safe.isSafe(motion::PolyTrajectory(0.0, executed)));
}

TEST(ExplorationProblem, NoSafePlanWhenStartingInUnknownSpace) {
  Fixture f;
  ExplorationProblem problem(ExplorationProblem::Config{}, f.grid, f.primitives, f.safe, f.information, nullptr);
  const auto result = Mcts(Mcts::Config{}).plan(problem, restState({0.5, 0.5, 1.5}, 0.0), TerminationCondition(300), 1);
  EXPECT_EQ(result.status, PlanStatus::kNoSafePlan);
  EXPECT_TRUE(result.actions.empty());
}

// A hover first and the same moves after it end where moving first and hovering last end;
// with R_dist(x_T) alone they tie, and the receding horizon executes only the hover. The
// early-progress term makes the sequence that closes in sooner score higher, by exactly
// alpha * early_progress * (its extra progress summed over the steps) / T.
TEST(ExplorationProblem, AmongEquallyCloseEndsTheSequenceThatClosesInSoonerScoresHigher) {
  Fixture f;
  for (float& o : f.grid.occupancy) o = 0.05F;
  f.safe.update(f.grid);
  const std::vector<Eigen::Vector3d> views{{7.0, 4.0, 1.5}};
  f.distance.compute(f.grid, f.safe.safeMask(), views);
  ExplorationProblem::Config pc;
  pc.alpha = 2.0;
  ExplorationProblem problem(pc, f.grid, f.primitives, f.safe, f.information, &f.distance);
  const motion::FlatState x0 = restState({3.0, 4.0, 1.5}, 0.0);
  const motion::FlatState x1 = restState({4.0, 4.0, 1.5}, 0.0);
  const motion::FlatState x2 = restState({5.0, 4.0, 1.5}, 0.0);
  const std::vector<motion::FlatState> late{x0, x0, x1, x2}, early{x0, x1, x2, x2};
  const double d1 = f.distance.reward(x0.position_m, x1.position_m);
  const double d2 = f.distance.reward(x0.position_m, x2.position_m);
  ASSERT_GT(d1, 0.9);  // the field leads straight along +x
  ASSERT_GT(d2, d1 + 0.9);
  EXPECT_NEAR(problem.distanceGain(late), d2 + pc.early_progress * (0.0 + d1 + d2) / 3.0, 1e-12);
  EXPECT_NEAR(problem.distanceGain(early), d2 + pc.early_progress * (d1 + d2 + d2) / 3.0, 1e-12);
  EXPECT_NEAR(problem.distanceGain(early) - problem.distanceGain(late), pc.early_progress * d2 / 3.0, 1e-12);
  // The reward is R_inf of the views at x_1..x_T plus alpha times that gain.
  for (const std::vector<motion::FlatState>* path : {&late, &early}) {
    std::vector<ViewPose> poses;
    for (std::size_t t = 1; t < path->size(); ++t) poses.push_back({(*path)[t].position_m, (*path)[t].yaw_rad});
    const double information = f.information.sequence(f.grid, poses);
    EXPECT_NEAR(problem.reward(*path), information + pc.alpha * problem.distanceGain(*path), 1e-9 * (1.0 + information));
  }
  // Off: the paper's R_dist(x_T), and the tie.
  pc.early_progress = 0.0;
  ExplorationProblem paper(pc, f.grid, f.primitives, f.safe, f.information, &f.distance);
  EXPECT_NEAR(paper.distanceGain(early), d2, 1e-12);
  EXPECT_NEAR(paper.distanceGain(late), d2, 1e-12);
}

// PlanConstraints::min_clearance_m: from a start 0.8 m from the unknown and facing it, with
// the escape radius 0.35 m and a minimum clearance of 0.45 m, exactly the actions whose samples
// all keep 0.45 m remain; without it, exactly those keeping 0.35 m (clearances sampled as the
// safe set samples a segment).
TEST(ExplorationProblem, AMinimumClearanceRejectsExactlyTheActionsThatComeCloserThanIt) {
  Fixture f;
  SafeSet::Config sc;
  sc.collision_radius_m = 0.35;
  SafeSet escape(sc);
  escape.update(f.grid);
  const motion::FlatState start = restState({4.0, 1.75, 1.5}, -M_PI / 2);
  // 0.8 m to the wall straight across; the point lies off its cell centre, so its clearance is a
  // few millimetres more.
  ASSERT_NEAR(*escape.clearance_m(start.position_m), 0.8, 0.01);
  const double c0 = 0.45;
  const ExplorationProblem loose(ExplorationProblem::Config{}, f.grid, f.primitives, escape, f.information, nullptr);
  const ExplorationProblem kept(ExplorationProblem::Config{}, f.grid, f.primitives, escape, f.information, nullptr,
                                PlanConstraints{.min_clearance_m = c0});
  int closer = 0, keeping = 0;
  for (int a = 0; a < f.primitives.size(); ++a)
    for (const bool last : {false, true}) {
      const auto seg = f.primitives.segment(start, a, last ? PrimitiveEnding::kStop : PrimitiveEnding::kMoving);
      if (!seg) continue;
      const int n = std::max(1, static_cast<int>(std::ceil(seg->duration_s / sc.sample_interval_s)));
      double least = 1e9;
      for (int i = 0; i <= n; ++i)
        least = std::min(least, escape.clearance_m(seg->evaluate(seg->duration_s * i / n).position_m).value_or(0.0));
      EXPECT_EQ(loose.step(start, a, last).has_value(), least >= 0.35) << "action " << a;
      EXPECT_EQ(kept.step(start, a, last).has_value(), least >= c0) << "action " << a;
      closer += least >= 0.35 && least < c0 ? 1 : 0;
      keeping += least >= c0 ? 1 : 0;
    }
  EXPECT_GT(closer, 0);   // the constraint rejects some actions the radius allows
  EXPECT_GT(keeping, 0);  // and leaves some
}

}  // namespace
}  // namespace murmur::planning
