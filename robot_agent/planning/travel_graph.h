#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"

namespace murmur::planning {

class SafeSet;

/// A roadmap of where the team has flown, beyond the local grid: the distance reward's travel
/// distance to targets (views, frontiers) the local grid does not hold (Sec. V-C's boundary
/// values, by travel along flown space instead of straight lines through walls).
///
/// Nodes are the cubes of node_spacing_m that hold a place a body has been (the robot's own
/// trail, teammates' sensor origins); a node stands at its first place. Edges join:
/// * consecutive places of one trail closer than chain_m (the body flew between them);
/// * places closer than link_m, of any trails (both bodies were there, and two bodies on
///   either side of a wall are at least twice their clearance apart);
/// * a place and nodes the safe set sees a straight, clear way to (linkInSight).
/// Targets attach to nodes within attach_m (attach_scale x the straight distance) unless a
/// straight, clear way to them was seen (verified, at that distance). Pure; not thread-safe.
class TravelGraph {
 public:
  struct Config {
    double node_spacing_m = 0.25;  ///< cube edge of a node (its diagonal stays below link_m + a wall)
    double chain_m = 1.5;          ///< consecutive places of one trail closer than this are joined
    double link_m = 0.45;          ///< places of any trails closer than this are joined
    double sight_m = 3.0;          ///< linkInSight() looks this far
    double verify_m = 6.0;         ///< verify() looks this far for a target's clear straight ways
    double sight_clearance_m = 0.35;  ///< a straight way is clear when every point keeps this (SafeSet clearance)
    double attach_m = 6.0;         ///< an unverified target attaches to nodes this near
    double attach_scale = 1.5;     ///< and costs this much per straight metre
    int max_target_links = 4;      ///< nearest nodes a target attaches to (verified or not)
    int max_sight_tries = 16;      ///< straight ways tried per place or target and call, nearest first
    int max_tries_per_trail = 3;   ///< of those, per trail (linkInSight: teammates' trails, not only the own)
    /// A target nearer, by travel, to a teammate's latest place than to the robot counts this
    /// much farther (claim()): teammates spread over branches instead of racing to the same
    /// view. 0: off.
    double claim_penalty_m = 10.0;

    template <class V>
    void visitFields(V& v) {
      v("node_spacing_m", node_spacing_m);
      v("chain_m", chain_m);
      v("link_m", link_m);
      v("sight_m", sight_m);
      v("verify_m", verify_m);
      v("sight_clearance_m", sight_clearance_m);
      v("attach_m", attach_m);
      v("attach_scale", attach_scale);
      v("max_target_links", max_target_links);
      v("max_sight_tries", max_sight_tries);
      v("max_tries_per_trail", max_tries_per_trail);
      v("claim_penalty_m", claim_penalty_m);
    }
    void validate(config::Issues& issues) const;
  };

  /// A point to travel to (a view, a frontier), with an id that keeps its verified links.
  struct Target {
    std::uint64_t id = 0;
    Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
    double penalty_m = 0.0;  ///< added to every path to it (a view worth less counts farther)
  };

  /// The trail key of the robot's own trail (teammates' are robot << 16 | incarnation).
  static constexpr std::uint32_t kOwnTrail = 0xFFFFFFFFU;

  explicit TravelGraph(Config config) : config_(config) {}

  const Config& config() const { return config_; }
  /// Adds a place of trail `trail` (a robot and incarnation) at position `order` along it
  /// (increasing with time; places may arrive in any order).
  void addPlace(std::uint32_t trail, std::uint64_t order, const Eigen::Vector3d& p_W);
  /// Joins the node at p_W to every node within sight_m that `safe` sees a clear straight way
  /// to (both ends in its grid). Returns the edges added.
  int linkInSight(const Eigen::Vector3d& p_W, const SafeSet& safe);
  /// Records, for each target in `safe`'s grid, the nearest nodes within verify_m it has a
  /// clear straight way to, up to max_target_links (kept for later solves, even when the
  /// target leaves the grid).
  void verify(std::span<const Target> targets, const SafeSet& safe);

  /// Splits the nodes among the robots by travel distance (one multi-source Dijkstra): from
  /// the node at own_W (the robot) and from the latest place of every trail but `own_trail`
  /// (its teammates, as their sensor origins last told). solve() then adds claim_penalty_m to
  /// the targets that attach nearest at a node a teammate is nearer to. Returns the teammates'
  /// places it used.
  int claim(const Eigen::Vector3d& own_W, std::uint32_t own_trail = kOwnTrail);
  /// claim_penalty_m if the target `id`'s nearest verified link is a teammate's node, else 0.
  double claimPenaltyOf(std::uint64_t id) const;
  /// True if the last claim() gave node `node` to a teammate.
  bool claimed(int node) const {
    return static_cast<std::size_t>(node) < owner_.size() && owner_[static_cast<std::size_t>(node)] > 0;
  }
  /// Multi-source shortest travel distances from `targets` to every node. Targets listed in
  /// `local_only` (inside the local grid, where the grid's own field finds them) count only
  /// through verified links. Returns, per target, whether it reached a node. Verified links of
  /// targets not listed are forgotten.
  std::vector<bool> solve(std::span<const Target> targets, const std::vector<bool>& local_only);
  /// Travel distance (m) from node `node` to the nearest target of the last solve (+inf: none).
  double distanceAt(int node) const { return distance_[static_cast<std::size_t>(node)]; }
  /// Position of node `node` (its first place).
  const Eigen::Vector3d& position(int node) const { return nodes_[static_cast<std::size_t>(node)].position_W; }
  /// Nodes whose position lies in the box [min_W, max_W).
  std::vector<int> nodesInBox(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W) const;
  int nodeCount() const { return static_cast<int>(nodes_.size()); }
  std::int64_t edgeCount() const { return edges_; }
  /// The node at p_W's cube, or -1.
  int nodeAt(const Eigen::Vector3d& p_W) const;
  /// The neighbours of a node and the edges' lengths.
  const std::vector<std::pair<int, float>>& neighbours(int node) const { return nodes_[static_cast<std::size_t>(node)].edges; }

 private:
  struct Node {
    Eigen::Vector3d position_W;
    std::vector<std::pair<int, float>> edges;
    std::uint32_t trail = kNoTrail;  ///< the trail of its first place
  };
  static constexpr std::uint32_t kNoTrail = 0xFFFFFFFEU;
  struct Place {
    Eigen::Vector3d position_W;
    int node = -1;
  };
  std::int64_t keyOf(const Eigen::Vector3i& cube) const;
  Eigen::Vector3i cubeOf(const Eigen::Vector3d& p_W) const;
  int nodeFor(const Eigen::Vector3d& p_W, std::uint32_t trail);
  /// Joins two nodes by the straight distance between their positions.
  void join(int a, int b);
  /// Nodes within radius_m of p_W (by node position), nearest first.
  void nodesNear(const Eigen::Vector3d& p_W, double radius_m, std::vector<int>& out) const;
  bool clearWay(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, const SafeSet& safe) const;
  double claimPenalty(const std::vector<std::pair<int, float>>& links) const;

  Config config_;
  std::vector<Node> nodes_;
  std::unordered_map<std::int64_t, int> cubes_;                ///< node cube -> node
  std::unordered_map<std::int64_t, std::vector<int>> buckets_;  ///< 2 m cubes -> nodes, for range queries
  std::map<std::uint32_t, std::map<std::uint64_t, Place>> trails_;
  std::unordered_map<std::uint64_t, std::vector<std::pair<int, float>>> verified_;
  std::vector<double> distance_;
  std::vector<int> owner_;  ///< per node after claim(): 0 the robot, k > 0 a teammate, -1 none
  std::int64_t edges_ = 0;
};

}  // namespace murmur::planning
