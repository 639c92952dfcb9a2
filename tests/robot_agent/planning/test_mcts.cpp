#include <gtest/gtest.h>

#include <random>
#include <set>
#include <vector>

#include "robot_agent/planning/mcts.h"

namespace murmur::planning {
namespace {

// Toy problem: a robot on a W x H board moves N/S/E/W or stays; blocked cells are unsafe;
// the reward of a sequence is the sum of the values of the distinct cells visited after x_0.
class GridWorld {
 public:
  struct State {
    int x = 0, y = 0;
    bool operator==(const State&) const = default;
  };
  GridWorld(int w, int h, std::uint32_t seed, double blocked_fraction) : w_(w), h_(h), value_(static_cast<std::size_t>(w * h)), blocked_(value_.size()) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < value_.size(); ++i) {
      value_[i] = u(rng) < 0.3 ? u(rng) : 0.0;
      blocked_[i] = u(rng) < blocked_fraction;
    }
  }
  int numActions() const { return 5; }
  std::optional<State> step(const State& s, int a, bool last) {
    if (last) ++last_calls;
    static constexpr int kDx[5] = {0, 1, -1, 0, 0}, kDy[5] = {0, 0, 0, 1, -1};
    const State n{s.x + kDx[a], s.y + kDy[a]};
    if (!safe(n)) return std::nullopt;
    return n;
  }
  double reward(std::span<const State> path) {
    std::set<int> seen;
    double r = 0.0;
    for (std::size_t t = 1; t < path.size(); ++t)
      if (seen.insert(index(path[t])).second) r += value_[static_cast<std::size_t>(index(path[t]))];
    return r;
  }
  bool safe(const State& s) const {
    return s.x >= 0 && s.y >= 0 && s.x < w_ && s.y < h_ && !blocked_[static_cast<std::size_t>(index(s))];
  }
  void block(int x, int y) { blocked_[static_cast<std::size_t>(index({x, y}))] = true; }
  void unblock(int x, int y) { blocked_[static_cast<std::size_t>(index({x, y}))] = false; }
  int last_calls = 0;

 private:
  int index(const State& s) const { return s.y * w_ + s.x; }
  int w_, h_;
  std::vector<double> value_;
  std::vector<bool> blocked_;
};
static_assert(MctsProblem<GridWorld>);

// Oracle: enumerate all action sequences of the horizon; returns the best reward and how many
// sequences reach it.
std::pair<double, int> bruteBest(GridWorld& world, const GridWorld::State& root, int horizon) {
  double best = -1.0;
  int count = 0;
  std::vector<GridWorld::State> path{root};
  std::function<void()> rec = [&]() {
    if (static_cast<int>(path.size()) == horizon + 1) {
      const double r = world.reward(path);
      if (r > best + 1e-12) {
        best = r;
        count = 1;
      } else if (std::abs(r - best) <= 1e-12) {
        ++count;
      }
      return;
    }
    for (int a = 0; a < world.numActions(); ++a) {
      const auto n = world.step(path.back(), a, static_cast<int>(path.size()) == horizon);
      if (!n) continue;
      path.push_back(*n);
      rec();
      path.pop_back();
    }
  };
  rec();
  return {best, count};
}

TEST(Mcts, DefaultsFollowTheArchitectureNotes) {
  Mcts::Config c;
  EXPECT_NEAR(c.explorationConstant(), 0.18 * 9 + 0.31, 1e-12);
  const int horizons[] = {1, 2, 3, 4, 5, 6, 8};
  const std::int64_t budgets[] = {512, 512, 1024, 1024, 2048, 4000, 4000};
  for (int i = 0; i < 7; ++i) {
    c.horizon = horizons[i];
    EXPECT_EQ(c.iterationBudget(), budgets[i]);
  }
  config::Issues issues;
  c.horizon = 0;
  c.validate(issues);
  EXPECT_FALSE(issues.empty());
}

TEST(Mcts, FindsTheKnownOptimalSequenceWithEnoughIterations) {
  Mcts::Config c;
  c.horizon = 4;
  const Mcts mcts(c);
  int checked = 0;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    GridWorld world(9, 9, seed, 0.15);
    const GridWorld::State root{4, 4};
    world.unblock(4, 4);
    const auto [best, count] = bruteBest(world, root, c.horizon);
    if (best <= 0.0) continue;
    const auto result = mcts.plan(world, root, TerminationCondition(4000), 100 + seed);
    ASSERT_EQ(result.status, PlanStatus::kPlanned);
    EXPECT_NEAR(result.reward, best, 1e-12) << "seed " << seed << " (" << count << " optimal sequences)";
    EXPECT_EQ(static_cast<int>(result.actions.size()), c.horizon);
    EXPECT_NEAR(world.reward(result.states), result.reward, 1e-12);
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

// Horizon 6 has 15,625 sequences: with the default budget (4,000) the search finds the optimum
// in most worlds (4 of these 6; 23 of 30 in a wider sweep) and comes close in the others.
constexpr double kNearOptimal = 0.75;
TEST(Mcts, FindsTheOptimumOfALargerTreeThanItsBudget) {
  Mcts::Config c;
  c.horizon = 6;
  const Mcts mcts(c);
  int found = 0, total = 0;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    GridWorld world(13, 13, seed, 0.1);
    const GridWorld::State root{6, 6};
    world.unblock(6, 6);
    const double best = bruteBest(world, root, c.horizon).first;
    const auto result = mcts.plan(world, root, TerminationCondition(c.iterationBudget()), seed);
    ASSERT_EQ(result.status, PlanStatus::kPlanned);
    EXPECT_LE(result.reward, best + 1e-12);
    EXPECT_GE(result.reward, kNearOptimal * best) << "seed " << seed;
    if (std::abs(result.reward - best) < 1e-12) ++found;
    ++total;
  }
  EXPECT_GE(found, 4) << "of " << total;
}

TEST(Mcts, NeverReturnsAnUnsafePlan) {
  Mcts::Config c;
  c.horizon = 5;
  const Mcts mcts(c);
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    GridWorld world(7, 7, seed, 0.45);
    world.unblock(3, 3);
    const GridWorld::State root{3, 3};
    const auto result = mcts.plan(world, root, TerminationCondition(300), seed);
    if (result.status != PlanStatus::kPlanned) continue;
    ASSERT_EQ(result.states.size(), result.actions.size() + 1);
    EXPECT_EQ(result.states.front(), root);
    GridWorld::State s = root;
    for (std::size_t i = 0; i < result.actions.size(); ++i) {
      const auto n = world.step(s, result.actions[i], i + 1 == result.actions.size());
      ASSERT_TRUE(n);
      EXPECT_TRUE(world.safe(*n));
      EXPECT_EQ(*n, result.states[i + 1]);
      s = *n;
    }
  }
}

TEST(Mcts, ReportsNoSafePlanWhenBoxedIn) {
  GridWorld world(5, 5, 3, 0.0);
  world.block(1, 2);
  world.block(3, 2);
  world.block(2, 1);
  world.block(2, 3);
  // From (2, 2) only "stay" is safe; with staying unsafe too (blocked below), nothing is.
  const Mcts mcts(Mcts::Config{});
  const auto ok = mcts.plan(world, GridWorld::State{2, 2}, TerminationCondition(1000), 1);
  EXPECT_EQ(ok.status, PlanStatus::kPlanned);  // staying in place is safe
  EXPECT_EQ(ok.actions, std::vector<int>(3, 0));
  world.block(2, 2);
  const auto none = mcts.plan(world, GridWorld::State{2, 2}, TerminationCondition(1000), 1);
  EXPECT_EQ(none.status, PlanStatus::kNoSafePlan);
  EXPECT_LT(none.stats.iterations, 10);  // the dead root stops the search early
  EXPECT_EQ(none.firstAction(), -1);
}

TEST(Mcts, DeterministicForAFixedSeedAndHonoursTheBudget) {
  const Mcts mcts(Mcts::Config{});
  GridWorld world(9, 9, 4, 0.2);
  world.unblock(4, 4);
  const auto a = mcts.plan(world, GridWorld::State{4, 4}, TerminationCondition(200), 77);
  const auto b = mcts.plan(world, GridWorld::State{4, 4}, TerminationCondition(200), 77);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.reward, b.reward);
  EXPECT_EQ(a.stats.nodes, b.stats.nodes);
  EXPECT_EQ(a.stats.iterations, 200);
  int calls = 0;
  const auto c = mcts.plan(world, GridWorld::State{4, 4}, TerminationCondition(200, [&] { return ++calls > 50; }), 77);
  EXPECT_EQ(c.stats.iterations, 50);
  // The last flag is passed exactly for steps at depth horizon - 1.
  world.last_calls = 0;
  Mcts::Config one;
  one.horizon = 1;
  const auto d = Mcts(one).plan(world, GridWorld::State{4, 4}, TerminationCondition(100), 1);
  EXPECT_EQ(d.status, PlanStatus::kPlanned);
  EXPECT_GT(world.last_calls, 0);
  EXPECT_LE(world.last_calls, 5 + 100);
}

}  // namespace
}  // namespace murmur::planning
