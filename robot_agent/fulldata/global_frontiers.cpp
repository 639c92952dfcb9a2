#include "robot_agent/fulldata/global_frontiers.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace murmur::fulldata {
namespace {

// As planning's GridSnapshotBuilder (OccupancyGrid::probability): float log-odds, float exp.
float probabilityOfFixed(int q) {
  const float log_odds = static_cast<float>(q) / mapping::OccupancyGrid::kLogOddsScale;
  return 1.0F / (1.0F + std::exp(-log_odds));
}

int toFixed(float log_odds) { return static_cast<int>(std::lround(log_odds * mapping::OccupancyGrid::kLogOddsScale)); }

auto zyx(const Eigen::Vector3i& c) { return std::make_tuple(c.z(), c.y(), c.x()); }

}  // namespace

void GlobalFrontiers::Config::validate(config::Issues& issues) const {
  issues.check(region_min_m.allFinite() && region_max_m.allFinite(), "region_max_m", "must be finite");
  issues.check((region_min_m.array() < region_max_m.array()).all(), "region_max_m", "must exceed region_min_m on every axis");
  issues.check(free_max_probability > 0.0 && free_max_probability < 0.5, "free_max_probability", "must lie in (0, 0.5)");
  issues.check(unknown_band >= 0.0 && unknown_band < 0.5, "unknown_band", "must lie in [0, 0.5)");
  issues.check(std::isfinite(cluster_edge_m) && cluster_edge_m > 0.0, "cluster_edge_m", "must be positive");
}

GlobalFrontiers::GlobalFrontiers(const mapping::OccupancyGrid::Config& cells, const Config& config)
    : cells_(cells), config_(config), min_q_(toFixed(cells.min_log_odds)) {
  const double res = static_cast<double>(cells.resolution_m);
  for (int i = 0; i < 3; ++i) {
    region_.min[i] = static_cast<int>(std::ceil(config.region_min_m[i] / res - 0.5));
    region_.max[i] = static_cast<int>(std::floor(config.region_max_m[i] / res - 0.5)) + 1;
  }
  const int max_q = toFixed(cells.max_log_odds);
  for (int q = min_q_; q <= std::max(max_q, min_q_); ++q) {
    const float p = probabilityOfFixed(q);
    free_.push_back(p <= config.free_max_probability ? 1 : 0);
    unknown_.push_back(std::abs(p - 0.5) <= config.unknown_band ? 1 : 0);
  }
}

bool GlobalFrontiers::isFree(int q) const {
  const int i = q - min_q_;
  if (i >= 0 && i < static_cast<int>(free_.size())) return free_[static_cast<std::size_t>(i)] != 0;
  return probabilityOfFixed(q) <= config_.free_max_probability;
}

bool GlobalFrontiers::isUnknown(int q) const {
  const int i = q - min_q_;
  if (i >= 0 && i < static_cast<int>(unknown_.size())) return unknown_[static_cast<std::size_t>(i)] != 0;
  return std::abs(probabilityOfFixed(q) - 0.5) <= config_.unknown_band;
}

std::vector<Eigen::Vector3i> GlobalFrontiers::cells(const GlobalOccupancyGrid& grid) const {
  constexpr int kEdge = GlobalOccupancyGrid::kBlockEdge;
  const Eigen::Vector3i offsets[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  std::vector<Eigen::Vector3i> out;
  // Only free cells can be frontiers, and free cells live in allocated blocks: scan those.
  grid.forEachBlock([&](const Eigen::Vector3i& first, const auto& values) {
    for (int z = 0; z < kEdge; ++z)
      for (int y = 0; y < kEdge; ++y)
        for (int x = 0; x < kEdge; ++x) {
          if (!isFree(values[static_cast<std::size_t>(x + kEdge * (y + kEdge * z))])) continue;
          const Eigen::Vector3i cell = first + Eigen::Vector3i(x, y, z);
          if (!region_.contains(cell)) continue;
          for (const Eigen::Vector3i& o : offsets) {
            const Eigen::Vector3i local(x + o.x(), y + o.y(), z + o.z());
            const Eigen::Vector3i nb = cell + o;
            if (!region_.contains(nb)) continue;
            const bool inside_block = (local.array() >= 0).all() && (local.array() < kEdge).all();
            const int q = inside_block ? values[static_cast<std::size_t>(local.x() + kEdge * (local.y() + kEdge * local.z()))]
                                       : grid.rawLogOdds(nb);
            if (isUnknown(q)) {
              out.push_back(cell);
              break;
            }
          }
        }
  });
  std::sort(out.begin(), out.end(), [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) { return zyx(a) < zyx(b); });
  return out;
}

std::vector<FrontierCluster> GlobalFrontiers::clusters(const GlobalOccupancyGrid& grid) const {
  const double res = static_cast<double>(cells_.resolution_m);
  std::map<std::tuple<int, int, int>, std::pair<Eigen::Vector3d, int>> bins;
  for (const Eigen::Vector3i& c : cells(grid)) {
    const Eigen::Vector3d center_W = (c.cast<double>().array() + 0.5).matrix() * res;
    const Eigen::Vector3i cube = (center_W / config_.cluster_edge_m).array().floor().cast<int>();
    auto& [sum, n] = bins[zyx(cube)];
    if (n == 0) sum.setZero();
    sum += center_W;
    ++n;
  }
  std::vector<FrontierCluster> out;
  out.reserve(bins.size());
  for (const auto& [key, bin] : bins) out.push_back({bin.first / bin.second, bin.second});
  return out;
}

}  // namespace murmur::fulldata
