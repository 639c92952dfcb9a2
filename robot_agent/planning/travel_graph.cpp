#include "robot_agent/planning/travel_graph.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <tuple>

#include "robot_agent/planning/safe_set.h"

namespace murmur::planning {
namespace {

constexpr double kBucketM = 2.0;  // edge of the coarse cubes that index nodes for range queries

std::int64_t pack(const Eigen::Vector3i& c) {
  // 21 bits per axis, offset so that negative cubes pack too.
  constexpr std::int64_t kOff = 1 << 20;
  return ((c.x() + kOff) << 42) | ((c.y() + kOff) << 21) | (c.z() + kOff);
}

Eigen::Vector3i floorDiv(const Eigen::Vector3d& p, double edge) {
  return (p / edge).array().floor().cast<int>();
}

}  // namespace

void TravelGraph::Config::validate(config::Issues& issues) const {
  issues.check(node_spacing_m > 0.0, "node_spacing_m", "must be > 0");
  issues.check(chain_m >= 0.0, "chain_m", "must be >= 0");
  issues.check(link_m >= 0.0, "link_m", "must be >= 0");
  issues.check(node_spacing_m * std::sqrt(3.0) <= std::max(link_m, 1e-9) + 1e-9, "node_spacing_m",
               "its cube's diagonal must not exceed link_m (a node must not join places a wall may separate)");
  issues.check(sight_m >= 0.0, "sight_m", "must be >= 0");
  issues.check(sight_clearance_m >= 0.0, "sight_clearance_m", "must be >= 0");
  issues.check(attach_m >= 0.0, "attach_m", "must be >= 0");
  issues.check(verify_m >= 0.0, "verify_m", "must be >= 0");
  issues.check(attach_scale >= 1.0, "attach_scale", "must be >= 1");
  issues.check(max_target_links >= 1, "max_target_links", "must be >= 1");
  issues.check(max_sight_tries >= 1, "max_sight_tries", "must be >= 1");
  issues.check(max_tries_per_trail >= 1, "max_tries_per_trail", "must be >= 1");
}

std::int64_t TravelGraph::keyOf(const Eigen::Vector3i& cube) const { return pack(cube); }

Eigen::Vector3i TravelGraph::cubeOf(const Eigen::Vector3d& p_W) const { return floorDiv(p_W, config_.node_spacing_m); }

int TravelGraph::nodeAt(const Eigen::Vector3d& p_W) const {
  const auto it = cubes_.find(keyOf(cubeOf(p_W)));
  return it == cubes_.end() ? -1 : it->second;
}

int TravelGraph::nodeFor(const Eigen::Vector3d& p_W, std::uint32_t trail) {
  const auto [it, inserted] = cubes_.try_emplace(keyOf(cubeOf(p_W)), static_cast<int>(nodes_.size()));
  if (!inserted) return it->second;
  nodes_.push_back(Node{p_W, {}, trail});
  buckets_[pack(floorDiv(p_W, kBucketM))].push_back(it->second);
  return it->second;
}

void TravelGraph::join(int a, int b) {
  if (a == b) return;
  std::vector<std::pair<int, float>>& ea = nodes_[static_cast<std::size_t>(a)].edges;
  // Between the nodes' positions: a chain of places 0.2 m apart through 0.25 m cubes would
  // otherwise count 0.2 m per cube crossed.
  const auto length =
      static_cast<float>((nodes_[static_cast<std::size_t>(a)].position_W - nodes_[static_cast<std::size_t>(b)].position_W).norm());
  for (const auto& [n, l] : ea)
    if (n == b) return;
  ea.emplace_back(b, length);
  nodes_[static_cast<std::size_t>(b)].edges.emplace_back(a, length);
  ++edges_;
}

void TravelGraph::nodesNear(const Eigen::Vector3d& p_W, double radius_m, std::vector<int>& out) const {
  out.clear();
  const Eigen::Vector3i lo = floorDiv(p_W.array() - radius_m, kBucketM);
  const Eigen::Vector3i hi = floorDiv(p_W.array() + radius_m, kBucketM);
  const double r2 = radius_m * radius_m;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const auto it = buckets_.find(pack({x, y, z}));
        if (it == buckets_.end()) continue;
        for (const int n : it->second)
          if ((nodes_[static_cast<std::size_t>(n)].position_W - p_W).squaredNorm() <= r2) out.push_back(n);
      }
  // Nearest first, ties by node index: deterministic whatever the hash order.
  std::sort(out.begin(), out.end(), [&](int a, int b) {
    const double da = (nodes_[static_cast<std::size_t>(a)].position_W - p_W).squaredNorm();
    const double db = (nodes_[static_cast<std::size_t>(b)].position_W - p_W).squaredNorm();
    return da < db || (da == db && a < b);
  });
}

void TravelGraph::addPlace(std::uint32_t trail, std::uint64_t order, const Eigen::Vector3d& p_W) {
  if (!p_W.allFinite()) return;
  const int node = nodeFor(p_W, trail);
  std::map<std::uint64_t, Place>& places = trails_[trail];
  const auto [it, inserted] = places.try_emplace(order, Place{p_W, node});
  if (!inserted) return;
  // The body flew from the previous place of its trail to this one, and on to the next.
  const auto chain = [&](const Place& other) {
    const double d = (other.position_W - p_W).norm();
    if (d <= config_.chain_m) join(node, other.node);
  };
  if (it != places.begin()) chain(std::prev(it)->second);
  if (const auto next = std::next(it); next != places.end()) chain(next->second);
  // Two bodies this close shared the space between them.
  std::vector<int> near;
  nodesNear(p_W, config_.link_m, near);
  for (const int n : near) join(node, n);
}

bool TravelGraph::clearWay(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, const SafeSet& safe) const {
  const double length = (b_W - a_W).norm();
  const double step = 0.5 * safe.geometry().resolution_m;
  const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
  for (int i = 0; i <= n; ++i)
    if (!safe.keeps(a_W + (b_W - a_W) * (static_cast<double>(i) / n), config_.sight_clearance_m)) return false;
  return true;
}

int TravelGraph::linkInSight(const Eigen::Vector3d& p_W, const SafeSet& safe) {
  if (!safe.geometry().containsPoint(p_W)) return 0;
  const int node = nodeFor(p_W, kNoTrail);
  std::vector<int> near;
  nodesNear(p_W, config_.sight_m, near);
  const std::int64_t before = edges_;
  int tried = 0;
  // Nearest first, but a few per trail: the nearest are the robot's own trail, already chained,
  // while a teammate's trail a metre away is what a link joins the roadmap to.
  std::map<std::uint32_t, int> per_trail;
  for (const int n : near) {
    if (n == node || tried >= config_.max_sight_tries) continue;
    int& of_trail = per_trail[nodes_[static_cast<std::size_t>(n)].trail];
    if (of_trail >= config_.max_tries_per_trail) continue;
    const auto& edges = nodes_[static_cast<std::size_t>(node)].edges;
    if (std::any_of(edges.begin(), edges.end(), [n](const auto& e) { return e.first == n; })) continue;
    const Eigen::Vector3d& q = nodes_[static_cast<std::size_t>(n)].position_W;
    if (!safe.geometry().containsPoint(q)) continue;
    ++tried;
    ++of_trail;
    if (clearWay(p_W, q, safe)) join(node, n);
  }
  return static_cast<int>(edges_ - before);
}

void TravelGraph::verify(std::span<const Target> targets, const SafeSet& safe) {
  std::vector<int> near;
  for (const Target& t : targets) {
    if (!safe.geometry().containsPoint(t.position_W)) continue;
    std::vector<std::pair<int, float>>& links = verified_[t.id];
    if (static_cast<int>(links.size()) >= config_.max_target_links) continue;
    nodesNear(t.position_W, config_.verify_m, near);
    int tried = 0;
    for (const int n : near) {
      if (static_cast<int>(links.size()) >= config_.max_target_links || tried >= config_.max_sight_tries) break;
      if (std::any_of(links.begin(), links.end(), [n](const auto& e) { return e.first == n; })) continue;
      const Eigen::Vector3d& q = nodes_[static_cast<std::size_t>(n)].position_W;
      if (!safe.geometry().containsPoint(q)) continue;
      ++tried;
      if (clearWay(t.position_W, q, safe)) links.emplace_back(n, static_cast<float>((q - t.position_W).norm()));
    }
  }
}

int TravelGraph::claim(const Eigen::Vector3d& own_W, std::uint32_t own_trail) {
  owner_.assign(nodes_.size(), -1);
  if (config_.claim_penalty_m <= 0.0) return 0;
  std::vector<double> reach(nodes_.size(), std::numeric_limits<double>::infinity());
  using Entry = std::tuple<double, int, int>;  // distance, node, owner
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  const int own = nodeAt(own_W);
  if (own < 0) return 0;
  queue.emplace(0.0, own, 0);
  reach[static_cast<std::size_t>(own)] = 0.0;
  int teammates = 0;
  for (const auto& [trail, places] : trails_) {
    if (trail == own_trail || places.empty()) continue;
    const int n = places.rbegin()->second.node;
    ++teammates;
    if (reach[static_cast<std::size_t>(n)] > 0.0) {  // the robot keeps its own node
      reach[static_cast<std::size_t>(n)] = 0.0;
      queue.emplace(0.0, n, teammates);
    }
  }
  while (!queue.empty()) {
    const auto [d, n, who] = queue.top();
    queue.pop();
    if (d > reach[static_cast<std::size_t>(n)] || owner_[static_cast<std::size_t>(n)] >= 0) continue;
    owner_[static_cast<std::size_t>(n)] = who;
    for (const auto& [m, length] : nodes_[static_cast<std::size_t>(n)].edges)
      if (d + length < reach[static_cast<std::size_t>(m)]) {
        reach[static_cast<std::size_t>(m)] = d + length;
        queue.emplace(d + length, m, who);
      }
  }
  return teammates;
}

std::vector<bool> TravelGraph::solve(std::span<const Target> targets, const std::vector<bool>& local_only) {
  distance_.assign(nodes_.size(), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  const auto seed = [&](int n, double d) {
    if (d < distance_[static_cast<std::size_t>(n)]) {
      distance_[static_cast<std::size_t>(n)] = d;
      queue.emplace(d, n);
    }
  };
  std::vector<bool> reached(targets.size(), false);
  std::unordered_map<std::uint64_t, std::vector<std::pair<int, float>>> kept;
  std::vector<int> near;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const Target& t = targets[i];
    if (const auto it = verified_.find(t.id); it != verified_.end() && !it->second.empty()) {
      const double extra = claimPenalty(it->second) + t.penalty_m;
      for (const auto& [n, length] : it->second) seed(n, length + extra);
      reached[i] = true;
      kept.emplace(t.id, std::move(it->second));
      continue;
    }
    if (i < local_only.size() && local_only[i]) continue;
    nodesNear(t.position_W, config_.attach_m, near);
    if (static_cast<int>(near.size()) > config_.max_target_links) near.resize(static_cast<std::size_t>(config_.max_target_links));
    const double extra = (!near.empty() && claimed(near.front()) ? config_.claim_penalty_m : 0.0) + t.penalty_m;
    for (const int n : near)
      seed(n, config_.attach_scale * (nodes_[static_cast<std::size_t>(n)].position_W - t.position_W).norm() + extra);
    reached[i] = !near.empty();
  }
  verified_ = std::move(kept);
  while (!queue.empty()) {
    const auto [d, n] = queue.top();
    queue.pop();
    if (d > distance_[static_cast<std::size_t>(n)]) continue;
    for (const auto& [m, length] : nodes_[static_cast<std::size_t>(n)].edges) seed(m, d + length);
  }
  return reached;
}

double TravelGraph::claimPenalty(const std::vector<std::pair<int, float>>& links) const {
  if (links.empty()) return 0.0;
  const auto nearest = std::min_element(links.begin(), links.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  return claimed(nearest->first) ? config_.claim_penalty_m : 0.0;
}

double TravelGraph::claimPenaltyOf(std::uint64_t id) const {
  const auto it = verified_.find(id);
  return it == verified_.end() ? 0.0 : claimPenalty(it->second);
}

std::vector<int> TravelGraph::nodesInBox(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W) const {
  std::vector<int> out;
  for (int n = 0; n < nodeCount(); ++n) {
    const Eigen::Vector3d& p = nodes_[static_cast<std::size_t>(n)].position_W;
    if ((p.array() >= min_W.array()).all() && (p.array() < max_W.array()).all()) out.push_back(n);
  }
  return out;
}

}  // namespace murmur::planning
