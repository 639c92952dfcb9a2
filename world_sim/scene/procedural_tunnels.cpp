#include "world_sim/scene/procedural_tunnels.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "common/geometry/splitmix64.h"
#include "world_sim/scene/tunnel_field.h"

namespace murmur::scene {
namespace {

constexpr double kRockM = 2.0;  // least rock between the air of two passages that do not meet
constexpr double kStopeSetbackM = 1.0;    // rock between a stope's end and the shaft or chamber beyond the flat
constexpr double kStopeMinLengthM = 3.0;  // shorter openings are not made

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }
double rad(double deg) { return deg * std::numbers::pi / 180.0; }

double pointSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

double segmentSegment(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& b0, const Eigen::Vector2d& b1) {
  const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double d0 = cross(a1 - a0, b0 - a0), d1 = cross(a1 - a0, b1 - a0);
  const double d2 = cross(b1 - b0, a0 - b0), d3 = cross(b1 - b0, a1 - b0);
  if (((d0 > 0) != (d1 > 0)) && ((d2 > 0) != (d3 > 0))) return 0.0;
  return std::min({pointSegment(a0, b0, b1), pointSegment(a1, b0, b1), pointSegment(b0, a0, a1), pointSegment(b1, a0, a1)});
}

double boxSegment(const Eigen::AlignedBox3d& box, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d lo = box.min().head<2>(), hi = box.max().head<2>();
  const auto inside = [&](const Eigen::Vector2d& p) { return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all(); };
  if (inside(a) || inside(b)) return 0.0;
  const Eigen::Vector2d c[4] = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  double d = 1e18;
  for (int k = 0; k < 4; ++k) d = std::min(d, segmentSegment(a, b, c[k], c[(k + 1) % 4]));
  return d;
}

int find(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
  return i;
}

/// The network drawn from the config, step by step: grid, spanning tree and loops, chambers,
/// tunnel sizes, junction radii, floors along the tree, ramps, spurs, open ceilings.
class NetworkBuilder {
 public:
  explicit NetworkBuilder(const ProceduralTunnels::Config& c) : c_(c), rng_(c.seed) {}

  TunnelNetwork build() {
    placeGrid();
    const std::vector<std::pair<int, int>> edges = chooseEdges();
    placeChambers(edges);
    for (const auto& [a, b] : edges) {
      TunnelSegment s;
      s.from = a;
      s.to = b;
      s.width_m = rng_.uniform(c_.width_min_m, c_.width_max_m);
      s.height_m = rng_.uniform(c_.height_min_m, c_.height_max_m);
      net_.segments.push_back(s);
    }
    sizeJunctions();
    raiseFloors(edges.size() - loops_);
    addSpurs();
    openCeilings();
    return std::move(net_);
  }

 private:
  int chamberAt(int node) const {
    for (std::size_t k = 0; k < net_.chambers.size(); ++k)
      if (net_.chambers[k].node == node) return static_cast<int>(k);
    return -1;
  }
  Eigen::Vector2d xy(int node) const { return net_.nodes[static_cast<std::size_t>(node)].floor_W.head<2>(); }

  void placeGrid() {
    const double x0 = -0.5 * (c_.nodes_x - 1) * c_.node_spacing_m, y0 = -0.5 * (c_.nodes_y - 1) * c_.node_spacing_m;
    for (int j = 0; j < c_.nodes_y; ++j) {
      for (int i = 0; i < c_.nodes_x; ++i) {
        TunnelNode n;
        const double dx = rng_.uniform(-c_.node_jitter_m, c_.node_jitter_m);
        const double dy = rng_.uniform(-c_.node_jitter_m, c_.node_jitter_m);
        n.floor_W = {x0 + i * c_.node_spacing_m + dx, y0 + j * c_.node_spacing_m + dy, 0.0};
        net_.nodes.push_back(n);
      }
    }
    grid_nodes_ = static_cast<int>(net_.nodes.size());
  }

  /// A random spanning tree of the grid (Kruskal over shuffled edges), then a share of the rest.
  std::vector<std::pair<int, int>> chooseEdges() {
    std::vector<std::pair<int, int>> all;
    for (int j = 0; j < c_.nodes_y; ++j) {
      for (int i = 0; i < c_.nodes_x; ++i) {
        const int id = j * c_.nodes_x + i;
        if (i + 1 < c_.nodes_x) all.emplace_back(id, id + 1);
        if (j + 1 < c_.nodes_y) all.emplace_back(id, id + c_.nodes_x);
      }
    }
    for (std::size_t k = all.size(); k > 1; --k) std::swap(all[k - 1], all[rng_.below(k)]);
    std::vector<int> parent(net_.nodes.size());
    std::iota(parent.begin(), parent.end(), 0);
    std::vector<std::pair<int, int>> tree, rest;
    for (const auto& e : all) {
      const int ra = find(parent, e.first), rb = find(parent, e.second);
      if (ra == rb) {
        rest.push_back(e);
      } else {
        parent[static_cast<std::size_t>(ra)] = rb;
        tree.push_back(e);
      }
    }
    loops_ = static_cast<std::size_t>(std::lround(c_.loop_fraction * static_cast<double>(rest.size())));
    tree.insert(tree.end(), rest.begin(), rest.begin() + static_cast<std::ptrdiff_t>(loops_));
    return tree;
  }

  /// The start chamber at an inner junction, the others at junctions two grid steps apart,
  /// each far enough from the tunnels that do not enter it.
  void placeChambers(const std::vector<std::pair<int, int>>& edges) {
    const auto gridOf = [&](int n) { return Eigen::Vector2i(n % c_.nodes_x, n / c_.nodes_x); };
    for (int attempt = 0; attempt < 200 && static_cast<int>(net_.chambers.size()) < c_.chambers; ++attempt) {
      const bool start = net_.chambers.empty();
      const auto pick = [&](int n) { return n > 2 ? 1 + static_cast<int>(rng_.below(static_cast<std::uint64_t>(n - 2))) : 0; };
      int node = 0;
      if (start) {
        const int row = pick(c_.nodes_y);  // one draw per statement: a fixed order on every compiler
        node = row * c_.nodes_x + pick(c_.nodes_x);
      } else {
        node = static_cast<int>(rng_.below(static_cast<std::uint64_t>(grid_nodes_)));
      }
      TunnelChamber ch;
      ch.node = node;
      ch.floor_centre_W = net_.nodes[static_cast<std::size_t>(node)].floor_W;
      for (int a = 0; a < 3; ++a) ch.size_m[a] = rng_.uniform(c_.chamber_size_min_m[a], c_.chamber_size_max_m[a]);
      bool ok = true;
      for (const TunnelChamber& other : net_.chambers) ok = ok && (gridOf(other.node) - gridOf(node)).cwiseAbs().maxCoeff() >= 2;
      for (const auto& [a, b] : edges) {
        if (a == node || b == node) continue;
        ok = ok && boxSegment(ch.box(), xy(a), xy(b)) >= 0.5 * c_.width_max_m + 2.0 * c_.roughness_m + kRockM;
      }
      if (ok) net_.chambers.push_back(ch);
    }
    net_.start_chamber = 0;
  }

  void sizeJunctions() {
    for (const TunnelSegment& s : net_.segments) {
      for (int n : {s.from, s.to}) {
        TunnelNode& node = net_.nodes[static_cast<std::size_t>(n)];
        node.radius_m = std::max(node.radius_m, 0.5 * s.width_m + 2.0 * c_.roughness_m + 0.1);
        node.height_m = std::max(node.height_m, s.height_m);
      }
    }
  }

  /// Flat floor from node `n` along `dir` before a ramp may start: past its shaft or chamber.
  double flatLength(int n, const Eigen::Vector2d& dir) const {
    double flat = net_.nodes[static_cast<std::size_t>(n)].radius_m + 0.3;
    const int k = chamberAt(n);
    if (k >= 0) {
      const Eigen::Vector3d& size = net_.chambers[static_cast<std::size_t>(k)].size_m;
      const double exit = std::min(0.5 * size.x() / std::max(1e-9, std::abs(dir.x())), 0.5 * size.y() / std::max(1e-9, std::abs(dir.y())));
      flat = std::max(flat, exit + c_.roughness_m + 0.5);
    }
    return flat;
  }

  /// Sets a segment's ends and flats from its nodes; returns the ramp's horizontal length.
  double shape(TunnelSegment& s) const {
    s.start_W = net_.nodes[static_cast<std::size_t>(s.from)].floor_W;
    s.end_W = net_.nodes[static_cast<std::size_t>(s.to)].floor_W;
    const Eigen::Vector2d dir = (s.end_W - s.start_W).head<2>().normalized();
    s.flat_start_m = flatLength(s.from, dir);
    s.flat_end_m = s.dead_end ? net_.nodes[static_cast<std::size_t>(s.to)].radius_m + 0.3 : flatLength(s.to, -dir);
    return s.horizontalLengthM() - s.flat_start_m - s.flat_end_m;
  }

  double drawRise(double ramp_m) {
    return ramp_m > 1.0 ? rng_.uniform(-0.9, 0.9) * std::tan(rad(c_.max_slope_deg)) * ramp_m : 0.0;
  }

  /// Floors spread from the start chamber along the tree; loops whose ramp would be too steep stay rock.
  void raiseFloors(std::size_t tree_edges) {
    const int root = net_.chambers.empty() ? 0 : net_.chambers.front().node;
    std::vector<std::vector<int>> adjacent(net_.nodes.size());
    for (std::size_t k = 0; k < tree_edges; ++k) {
      adjacent[static_cast<std::size_t>(net_.segments[k].from)].push_back(static_cast<int>(k));
      adjacent[static_cast<std::size_t>(net_.segments[k].to)].push_back(static_cast<int>(k));
    }
    std::vector<bool> done(net_.nodes.size(), false);
    std::vector<int> queue{root};
    net_.nodes[static_cast<std::size_t>(root)].floor_W.z() = 0.5 * c_.elevation_range_m;
    done[static_cast<std::size_t>(root)] = true;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      for (int k : adjacent[static_cast<std::size_t>(queue[q])]) {
        TunnelSegment& s = net_.segments[static_cast<std::size_t>(k)];
        const int next = s.from == queue[q] ? s.to : s.from;
        if (done[static_cast<std::size_t>(next)]) continue;
        const double z = net_.nodes[static_cast<std::size_t>(queue[q])].floor_W.z() + drawRise(shape(s));
        net_.nodes[static_cast<std::size_t>(next)].floor_W.z() = std::clamp(z, 0.0, c_.elevation_range_m);
        done[static_cast<std::size_t>(next)] = true;
        queue.push_back(next);
      }
    }
    for (TunnelChamber& ch : net_.chambers) ch.floor_centre_W = net_.nodes[static_cast<std::size_t>(ch.node)].floor_W;
    std::vector<TunnelSegment> kept;
    for (std::size_t k = 0; k < net_.segments.size(); ++k) {
      TunnelSegment s = net_.segments[k];
      const double ramp = shape(s);
      if (k < tree_edges || (ramp > 0.0 && s.slopeDeg() <= c_.max_slope_deg)) kept.push_back(s);
    }
    net_.segments = std::move(kept);
  }

  /// Blind spurs from junctions, away from the tunnels already there.
  void addSpurs() {
    int made = 0;
    for (int attempt = 0; attempt < 12 * c_.dead_ends && made < c_.dead_ends; ++attempt) {
      const int n = static_cast<int>(rng_.below(static_cast<std::uint64_t>(grid_nodes_)));
      const double quarter = static_cast<double>(rng_.below(4));
      const double angle = 0.5 * std::numbers::pi * quarter + rad(rng_.uniform(-20.0, 20.0));
      const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
      TunnelSegment s;
      s.from = n;
      s.dead_end = true;
      const TunnelNode node = net_.nodes[static_cast<std::size_t>(n)];
      s.width_m = std::min(rng_.uniform(c_.width_min_m, c_.width_max_m), 2.0 * (node.radius_m - 2.0 * c_.roughness_m - 0.1));
      s.height_m = std::min(rng_.uniform(c_.height_min_m, c_.height_max_m), node.height_m);
      const double length = flatLength(n, dir) + rng_.uniform(c_.dead_end_length_min_m, c_.dead_end_length_max_m);
      const Eigen::Vector2d a = xy(n), b = a + length * dir;
      // Spurs stay within the junction grid's extent, so the world's box does not grow.
      bool ok = std::abs(b.x()) <= 0.5 * (c_.nodes_x - 1) * c_.node_spacing_m + c_.node_jitter_m &&
                std::abs(b.y()) <= 0.5 * (c_.nodes_y - 1) * c_.node_spacing_m + c_.node_jitter_m;
      for (const TunnelSegment& o : net_.segments) {
        const bool incident = o.from == n || o.to == n;
        const Eigen::Vector2d oa = xy(o.from), ob = xy(o.to);
        if (incident) {
          const Eigen::Vector2d od = (o.from == n ? ob - oa : oa - ob).normalized();
          ok = ok && dir.dot(od) < std::cos(rad(40.0));
        } else {
          ok = ok && segmentSegment(a, b, oa, ob) >= 0.5 * (s.width_m + o.width_m) + 4.0 * c_.roughness_m + kRockM;
        }
      }
      for (int m = 0; m < static_cast<int>(net_.nodes.size()); ++m) {
        if (m != n) ok = ok && pointSegment(xy(m), a, b) >= net_.nodes[static_cast<std::size_t>(m)].radius_m + 0.5 * s.width_m + kRockM;
      }
      for (const TunnelChamber& ch : net_.chambers) {
        if (ch.node != n) ok = ok && boxSegment(ch.box(), a, b) >= 0.5 * s.width_m + 2.0 * c_.roughness_m + kRockM;
      }
      if (!ok) continue;
      TunnelNode tip;
      tip.floor_W = {b.x(), b.y(), node.floor_W.z()};
      tip.radius_m = 0.5 * s.width_m + c_.roughness_m;
      tip.height_m = s.height_m;
      net_.nodes.push_back(tip);
      s.to = static_cast<int>(net_.nodes.size()) - 1;
      const double z = node.floor_W.z() + drawRise(shape(s));
      net_.nodes.back().floor_W.z() = std::clamp(z, 0.0, c_.elevation_range_m);
      shape(s);
      net_.segments.push_back(s);
      ++made;
    }
  }

  /// A share of the tunnels (none touching the start chamber) open their ceiling into a stope over
  /// their ramp span, kStopeSetbackM clear of the shafts and chambers at the ends. The lowest
  /// caps are taken first (ties in random order): each cap is stope_clear_height_m above the
  /// highest floor under it, and the lowest keep the world's box least tall.
  void openCeilings() {
    const int start_node = net_.chambers.empty() ? -1 : net_.chambers.front().node;
    std::vector<TunnelStope> eligible;
    for (std::size_t k = 0; k < net_.segments.size(); ++k) {
      const TunnelSegment& s = net_.segments[k];
      if (s.from == start_node || s.to == start_node) continue;
      TunnelStope st;
      st.segment = static_cast<int>(k);
      st.from_m = s.flat_start_m + kStopeSetbackM;
      st.to_m = s.horizontalLengthM() - s.flat_end_m - kStopeSetbackM;
      st.cap_z_m = std::max(s.floorZ(st.from_m), s.floorZ(st.to_m)) + c_.stope_clear_height_m;
      if (st.to_m - st.from_m >= kStopeMinLengthM) eligible.push_back(st);
    }
    for (std::size_t k = eligible.size(); k > 1; --k) std::swap(eligible[k - 1], eligible[rng_.below(k)]);
    std::stable_sort(eligible.begin(), eligible.end(), [](const TunnelStope& a, const TunnelStope& b) { return a.cap_z_m < b.cap_z_m; });
    const auto count = static_cast<std::size_t>(std::lround(c_.open_ceiling_fraction * static_cast<double>(net_.segments.size())));
    for (std::size_t k = 0; k < std::min(count, eligible.size()); ++k) {
      net_.segments[static_cast<std::size_t>(eligible[k].segment)].open_ceiling = true;
      net_.stopes.push_back(eligible[k]);
    }
  }

  const ProceduralTunnels::Config& c_;
  geometry::SplitMix64 rng_;
  TunnelNetwork net_;
  int grid_nodes_ = 0;
  std::size_t loops_ = 0;
};

}  // namespace

double TunnelSegment::floorZ(double s_m) const {
  const double ramp = horizontalLengthM() - flat_start_m - flat_end_m;
  if (s_m <= flat_start_m || ramp <= 0.0) return start_W.z();
  if (s_m >= flat_start_m + ramp) return end_W.z();
  return start_W.z() + (end_W.z() - start_W.z()) * (s_m - flat_start_m) / ramp;
}

double TunnelSegment::slopeDeg() const {
  const double ramp = horizontalLengthM() - flat_start_m - flat_end_m, rise = std::abs(end_W.z() - start_W.z());
  if (rise == 0.0) return 0.0;
  return ramp > 0.0 ? deg(std::atan2(rise, ramp)) : 90.0;
}

double TunnelSegment::centrelineLengthM() const {
  const double ramp = std::max(0.0, horizontalLengthM() - flat_start_m - flat_end_m);
  return horizontalLengthM() - ramp + std::hypot(ramp, end_W.z() - start_W.z());
}

double TunnelNetwork::centrelineLengthM() const {
  double sum = 0.0;
  for (const TunnelSegment& s : segments) sum += s.centrelineLengthM();
  return sum;
}

void ProceduralTunnels::Config::validate(murmur::config::Issues& issues) const {
  issues.check(nodes_x >= 2 && nodes_x <= 20, "nodes_x", "must be in [2, 20]");
  issues.check(nodes_y >= 2 && nodes_y <= 20, "nodes_y", "must be in [2, 20]");
  issues.check(node_spacing_m >= 8.0 && node_spacing_m <= 60.0, "node_spacing_m", "must be in [8, 60] m");
  issues.check(node_jitter_m >= 0.0 && node_jitter_m <= 0.2 * node_spacing_m, "node_jitter_m", "must be in [0, 0.2 node_spacing_m]");
  issues.check(loop_fraction >= 0.0 && loop_fraction <= 1.0, "loop_fraction", "must be in [0, 1]");
  issues.check(dead_ends >= 0 && dead_ends <= 100, "dead_ends", "must be in [0, 100]");
  issues.check(dead_end_length_min_m >= 1.0 && dead_end_length_min_m <= dead_end_length_max_m, "dead_end_length_min_m",
               "must be in [1, dead_end_length_max_m]");
  issues.check(dead_end_length_max_m <= node_spacing_m, "dead_end_length_max_m", "must be <= node_spacing_m");
  issues.check(width_min_m >= 1.0 && width_min_m <= width_max_m, "width_min_m", "must be in [1, width_max_m]");
  issues.check(width_max_m <= 0.4 * node_spacing_m, "width_max_m", "must be <= 0.4 node_spacing_m");
  issues.check(height_min_m >= 1.5 && height_min_m <= height_max_m, "height_min_m", "must be in [1.5, height_max_m]");
  issues.check(height_max_m <= 10.0, "height_max_m", "must be <= 10 m");
  issues.check(max_slope_deg >= 0.0 && max_slope_deg <= 30.0, "max_slope_deg", "must be in [0, 30]");
  issues.check(elevation_range_m >= 0.0 && elevation_range_m <= 30.0, "elevation_range_m", "must be in [0, 30] m");
  issues.check(chambers >= 1 && chambers <= 20, "chambers", "must be in [1, 20] (the first is the start chamber)");
  const double room = 2.0 * (node_spacing_m - 2.0 * node_jitter_m - 0.5 * width_max_m - 2.0 * roughness_m - kRockM);
  for (int a = 0; a < 3; ++a) {
    issues.check(chamber_size_min_m[a] <= chamber_size_max_m[a], "chamber_size_min_m", "must be <= chamber_size_max_m");
  }
  issues.check(chamber_size_min_m.head<2>().minCoeff() >= 6.0, "chamber_size_min_m",
               "x and y must be >= 6 m (the start area is the chamber less 1.5 m on each side)");
  issues.check(chamber_size_min_m.z() >= height_max_m, "chamber_size_min_m", "z must be >= height_max_m");
  issues.check(chamber_size_max_m.head<2>().maxCoeff() <= room, "chamber_size_max_m",
               "x and y must leave 2 m of rock to the tunnels around (<= 2 (node_spacing_m - 2 node_jitter_m - "
               "width_max_m / 2 - 2 roughness_m - 2))");
  issues.check(chamber_size_max_m.z() <= 20.0, "chamber_size_max_m", "z must be <= 20 m");
  issues.check(open_ceiling_fraction >= 0.0 && open_ceiling_fraction <= 1.0, "open_ceiling_fraction", "must be in [0, 1]");
  issues.check(stope_clear_height_m >= height_max_m + 1.0 && stope_clear_height_m <= 30.0, "stope_clear_height_m",
               "must be in [height_max_m + 1, 30] m");
  issues.check(roughness_m >= 0.0 && roughness_m <= 0.1 * width_min_m, "roughness_m", "must be in [0, 0.1 width_min_m]");
  issues.check(roughness_wavelength_m >= 0.5, "roughness_wavelength_m", "must be >= 0.5 m");
  issues.check(mesh_cell_m >= 0.1 && mesh_cell_m <= 0.25 * width_min_m, "mesh_cell_m", "must be in [0.1, 0.25 width_min_m]");
  // The distance field is sampled densely over the whole box: keep it within a few hundred MB.
  const double span_x = (nodes_x - 1) * node_spacing_m + 30.0, span_y = (nodes_y - 1) * node_spacing_m + 30.0;
  const double span_z = elevation_range_m + std::max(chamber_size_max_m.z(), stope_clear_height_m) + 3.0;
  issues.check(span_x * span_y * span_z / std::pow(std::max(mesh_cell_m, 0.01), 3) <= 2e8, "mesh_cell_m",
               "samples the box too finely (over 2e8 samples): raise it or shrink the grid");
}

TunnelNetwork ProceduralTunnels::network() const { return NetworkBuilder(config_).build(); }

World ProceduralTunnels::generate() const {
  const TunnelNetwork net = network();
  TunnelCarving carving;
  carving.seed = config_.seed;
  carving.roughness_m = config_.roughness_m;
  carving.roughness_wavelength_m = config_.roughness_wavelength_m;
  carving.cell_m = config_.mesh_cell_m;
  World world = carveTunnels(net, carving);
  if (!net.chambers.empty()) {
    const TunnelChamber& start = net.chambers[static_cast<std::size_t>(net.start_chamber)];
    const Eigen::Vector3d margin(0.5 * start.size_m.x() - 1.5, 0.5 * start.size_m.y() - 1.5, 0.0);
    world.start_region_W = Eigen::AlignedBox3d(start.floor_centre_W - margin,
                                               start.floor_centre_W + margin + Eigen::Vector3d(0.0, 0.0, start.size_m.z() - 0.5));
  }
  return world;
}

}  // namespace murmur::scene
