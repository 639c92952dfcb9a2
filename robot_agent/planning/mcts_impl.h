#pragma once
// Template implementation of Mcts::plan, included by mcts.h only.

#include <algorithm>
#include <numeric>

namespace murmur::planning {
namespace mcts_detail {

constexpr int kUntried = -1;
constexpr int kUnsafe = -2;

struct Node {
  int parent = -1;
  int action = -1;
  int depth = 0;
  int slots = -1;       // offset of this node's numActions child slots, -1 = not expanded yet
  int untried = 0;      // actions still to expand: the first `untried` of its permutation
  std::int64_t visits = 0;
  double total = 0.0;
  bool dead = false;    // no safe full-horizon sequence below
  bool has_terminal_reward = false;
  double terminal_reward = 0.0;
};

inline int randomBelow(std::mt19937_64& rng, int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); }

}  // namespace mcts_detail

template <MctsProblem P>
Mcts::Result<typename P::State> Mcts::plan(P& problem, const typename P::State& root, const TerminationCondition& stop,
                                           std::uint64_t seed) const {
  using State = typename P::State;
  using mcts_detail::Node;
  Result<State> result;
  const int horizon = config_.horizon;
  const int num_actions = problem.numActions();
  const double c_uct = config_.explorationConstant();
  std::mt19937_64 rng(seed);

  std::vector<Node> nodes(1);
  std::vector<State> states{root};
  std::vector<int> child;  // per expanded node: numActions slots (node index, kUntried, kUnsafe)
  std::vector<int> order;  // per expanded node: a random permutation of the actions
  std::vector<State> path;
  std::vector<int> path_actions, scratch(static_cast<std::size_t>(num_actions));
  double best_seen = 0.0;
  bool have_plan = false;

  auto expandSlots = [&](int n) {
    nodes[static_cast<std::size_t>(n)].slots = static_cast<int>(child.size());
    nodes[static_cast<std::size_t>(n)].untried = num_actions;
    child.insert(child.end(), static_cast<std::size_t>(num_actions), mcts_detail::kUntried);
    const std::size_t base = order.size();
    order.resize(base + static_cast<std::size_t>(num_actions));
    std::iota(order.begin() + static_cast<std::ptrdiff_t>(base), order.end(), 0);
    std::shuffle(order.begin() + static_cast<std::ptrdiff_t>(base), order.end(), rng);
  };
  auto slot = [&](int n, int a) -> int& {
    return child[static_cast<std::size_t>(nodes[static_cast<std::size_t>(n)].slots + a)];
  };
  auto allChildrenDead = [&](int n) {
    if (nodes[static_cast<std::size_t>(n)].untried > 0) return false;
    for (int a = 0; a < num_actions; ++a) {
      const int c = slot(n, a);
      if (c >= 0 && !nodes[static_cast<std::size_t>(c)].dead) return false;
    }
    return true;
  };

  while (!stop.shouldStop(result.stats.iterations) && !nodes[0].dead) {
    ++result.stats.iterations;
    // Selection and expansion.
    int node = 0;
    bool dead_end = false;
    while (nodes[static_cast<std::size_t>(node)].depth < horizon) {
      if (nodes[static_cast<std::size_t>(node)].slots < 0) expandSlots(node);
      int expanded = -1;
      while (nodes[static_cast<std::size_t>(node)].untried > 0) {
        Node& nd = nodes[static_cast<std::size_t>(node)];
        const int a = order[static_cast<std::size_t>(nd.slots + --nd.untried)];
        const bool last = nd.depth + 1 == horizon;
        std::optional<State> next = problem.step(states[static_cast<std::size_t>(node)], a, last);
        if (!next) {
          slot(node, a) = mcts_detail::kUnsafe;
          continue;
        }
        Node created;
        created.parent = node;
        created.action = a;
        created.depth = nd.depth + 1;
        expanded = static_cast<int>(nodes.size());
        slot(node, a) = expanded;
        nodes.push_back(created);
        states.push_back(std::move(*next));
        break;
      }
      if (expanded >= 0) {
        node = expanded;
        break;
      }
      // Fully expanded: UCT among live children.
      const Node& nd = nodes[static_cast<std::size_t>(node)];
      const double log_n = std::log(static_cast<double>(std::max<std::int64_t>(nd.visits, 1)));
      const double norm = (config_.normalize_rewards && best_seen > 0.0) ? best_seen : 1.0;
      int best = -1;
      double best_score = -std::numeric_limits<double>::infinity();
      for (int a = 0; a < num_actions; ++a) {
        const int c = slot(node, a);
        if (c < 0 || nodes[static_cast<std::size_t>(c)].dead) continue;
        const Node& cn = nodes[static_cast<std::size_t>(c)];
        const double n_c = static_cast<double>(std::max<std::int64_t>(cn.visits, 1));
        const double score = cn.total / n_c / norm + c_uct * std::sqrt(log_n / n_c);
        if (score > best_score) {
          best_score = score;
          best = c;
        }
      }
      if (best < 0) {
        dead_end = true;
        break;
      }
      node = best;
    }
    if (dead_end) {
      // Mark the dead end and every ancestor left without a live child.
      for (int n = node; n >= 0 && allChildrenDead(n); n = nodes[static_cast<std::size_t>(n)].parent)
        nodes[static_cast<std::size_t>(n)].dead = true;
      continue;
    }

    // Path from the root to the selected node.
    path.clear();
    path_actions.clear();
    for (int n = node; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent) {
      path.push_back(states[static_cast<std::size_t>(n)]);
      if (n > 0) path_actions.push_back(nodes[static_cast<std::size_t>(n)].action);
    }
    std::reverse(path.begin(), path.end());
    std::reverse(path_actions.begin(), path_actions.end());

    // Rollout: uniformly random safe actions to the horizon.
    bool failed = false;
    for (int depth = static_cast<int>(path_actions.size()); depth < horizon && !failed; ++depth) {
      std::iota(scratch.begin(), scratch.end(), 0);
      int remaining = num_actions;
      std::optional<State> next;
      while (remaining > 0 && !next) {
        const int r = mcts_detail::randomBelow(rng, remaining);
        const int a = scratch[static_cast<std::size_t>(r)];
        std::swap(scratch[static_cast<std::size_t>(r)], scratch[static_cast<std::size_t>(remaining - 1)]);
        --remaining;
        next = problem.step(path.back(), a, depth + 1 == horizon);
        if (next) path_actions.push_back(a);
      }
      if (next) {
        path.push_back(std::move(*next));
      } else {
        failed = true;
      }
    }

    double reward = 0.0;
    if (failed) {
      ++result.stats.failed_rollouts;  // rewards are >= 0: a failed rollout scores the minimum
    } else {
      Node& leaf = nodes[static_cast<std::size_t>(node)];
      if (leaf.depth == horizon && leaf.has_terminal_reward) {
        reward = leaf.terminal_reward;
      } else {
        reward = problem.reward(std::span<const State>(path));
        ++result.stats.reward_evaluations;
        if (leaf.depth == horizon) {
          leaf.has_terminal_reward = true;
          leaf.terminal_reward = reward;
        }
      }
      best_seen = std::max(best_seen, reward);
      if (!have_plan || reward > result.reward) {
        have_plan = true;
        result.reward = reward;
        result.actions = path_actions;
        result.states = path;
      }
    }
    for (int n = node; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent) {
      ++nodes[static_cast<std::size_t>(n)].visits;
      nodes[static_cast<std::size_t>(n)].total += reward;
    }
  }
  result.stats.nodes = static_cast<std::int64_t>(nodes.size());
  if (have_plan) {
    result.status = PlanStatus::kPlanned;
  } else {
    result.status = nodes[0].dead ? PlanStatus::kNoSafePlan : PlanStatus::kNoPlanInBudget;
    result.reward = 0.0;
  }
  return result;
}

}  // namespace murmur::planning
