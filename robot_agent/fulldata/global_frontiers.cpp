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

std::vector<Eigen::Vector3i> GlobalFrontiers::cells(const GlobalOccupancyGrid& grid, const Settled& settled) const {
  constexpr int kEdge = GlobalOccupancyGrid::kBlockEdge;
  using Cells = std::array<std::int16_t, GlobalOccupancyGrid::kBlockCells>;
  const Eigen::Vector3i offsets[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  const auto at = [](const Cells& c, int x, int y, int z) { return c[static_cast<std::size_t>(x + kEdge * (y + kEdge * z))]; };
  std::vector<Eigen::Vector3i> out;
  // Only free cells can be frontiers, and free cells live in allocated blocks: scan those,
  // with the six face neighbours of each block looked up once (nullptr: all unknown).
  grid.forEachBlock([&](const Eigen::Vector3i& first, const Cells& values) {
    const Cells* side[6];
    for (int k = 0; k < 6; ++k) side[k] = grid.findBlockCells(first + offsets[k] * kEdge);
    for (int z = 0; z < kEdge; ++z)
      for (int y = 0; y < kEdge; ++y)
        for (int x = 0; x < kEdge; ++x) {
          if (!isFree(at(values, x, y, z))) continue;
          const Eigen::Vector3i cell = first + Eigen::Vector3i(x, y, z);
          if (!region_.contains(cell)) continue;
          for (int k = 0; k < 6; ++k) {
            const Eigen::Vector3i& o = offsets[k];
            if (!region_.contains(cell + o)) continue;
            const int lx = x + o.x(), ly = y + o.y(), lz = z + o.z();
            const bool inside = lx >= 0 && lx < kEdge && ly >= 0 && ly < kEdge && lz >= 0 && lz < kEdge;
            const Cells* block = inside ? &values : side[k];
            const int q = block == nullptr ? 0 : at(*block, (lx + kEdge) % kEdge, (ly + kEdge) % kEdge, (lz + kEdge) % kEdge);
            if (isUnknown(q) && !(settled && settled(cell + o))) {
              out.push_back(cell);
              break;
            }
          }
        }
  });
  std::sort(out.begin(), out.end(), [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) { return zyx(a) < zyx(b); });
  return out;
}

std::vector<FrontierCluster> GlobalFrontiers::clusters(const GlobalOccupancyGrid& grid, const Settled& settled) const {
  const double res = static_cast<double>(cells_.resolution_m);
  std::map<std::tuple<int, int, int>, std::pair<Eigen::Vector3d, int>> bins;
  for (const Eigen::Vector3i& c : cells(grid, settled)) {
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
