#include "robot_agent/fulldata/global_frontiers.h"

#include <algorithm>
#include <cmath>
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

const std::array<Eigen::Vector3i, 6> GlobalFrontiers::kFaces = {
    Eigen::Vector3i(-1, 0, 0), Eigen::Vector3i(1, 0, 0),  Eigen::Vector3i(0, -1, 0),
    Eigen::Vector3i(0, 1, 0),  Eigen::Vector3i(0, 0, -1), Eigen::Vector3i(0, 0, 1)};

void GlobalFrontiers::blockCandidates(const GlobalOccupancyGrid& grid, const Eigen::Vector3i& first,
                                      std::vector<Candidate>& out) const {
  constexpr int kEdge = GlobalOccupancyGrid::kBlockEdge;
  using Cells = std::array<std::int16_t, GlobalOccupancyGrid::kBlockCells>;
  const Cells* values = grid.findBlockCells(first);
  if (values == nullptr) return;  // all unknown: no free cell
  const auto at = [](const Cells& c, int x, int y, int z) { return c[static_cast<std::size_t>(x + kEdge * (y + kEdge * z))]; };
  // Only free cells can be frontiers; the six face neighbours of the block are looked up once
  // (nullptr: all unknown).
  const Cells* side[6];
  for (int k = 0; k < 6; ++k) side[k] = grid.findBlockCells(first + kFaces[static_cast<std::size_t>(k)] * kEdge);
  for (int z = 0; z < kEdge; ++z)
    for (int y = 0; y < kEdge; ++y)
      for (int x = 0; x < kEdge; ++x) {
        if (!isFree(at(*values, x, y, z))) continue;
        const Eigen::Vector3i cell = first + Eigen::Vector3i(x, y, z);
        if (!region_.contains(cell)) continue;
        std::uint8_t faces = 0;
        for (int k = 0; k < 6; ++k) {
          const Eigen::Vector3i& o = kFaces[static_cast<std::size_t>(k)];
          if (!region_.contains(cell + o)) continue;
          const int lx = x + o.x(), ly = y + o.y(), lz = z + o.z();
          const bool inside = lx >= 0 && lx < kEdge && ly >= 0 && ly < kEdge && lz >= 0 && lz < kEdge;
          const Cells* block = inside ? values : side[k];
          const int q = block == nullptr ? 0 : at(*block, (lx + kEdge) % kEdge, (ly + kEdge) % kEdge, (lz + kEdge) % kEdge);
          if (isUnknown(q)) faces = static_cast<std::uint8_t>(faces | (1U << k));
        }
        if (faces != 0) out.push_back({cell, faces});
      }
}

bool GlobalFrontiers::isFrontier(const Candidate& candidate, const Settled& settled) {
  if (!settled) return candidate.unknown_faces != 0;
  for (int k = 0; k < 6; ++k)
    if ((candidate.unknown_faces >> k) & 1U)
      if (!settled(candidate.cell + kFaces[static_cast<std::size_t>(k)])) return true;
  return false;
}

std::vector<Eigen::Vector3i> GlobalFrontiers::cells(const GlobalOccupancyGrid& grid, const Settled& settled) const {
  std::vector<Candidate> candidates;
  grid.forEachBlock([&](const Eigen::Vector3i& first, const auto&) { blockCandidates(grid, first, candidates); });
  std::vector<Eigen::Vector3i> out;
  for (const Candidate& c : candidates)
    if (isFrontier(c, settled)) out.push_back(c.cell);
  std::sort(out.begin(), out.end(), [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) { return zyx(a) < zyx(b); });
  return out;
}

std::vector<Eigen::Vector3i> GlobalFrontiers::blocksInOrder(const GlobalOccupancyGrid& grid) {
  std::vector<Eigen::Vector3i> firsts;
  firsts.reserve(grid.blockCount());
  grid.forEachBlock([&](const Eigen::Vector3i& first, const auto&) { firsts.push_back(first); });
  std::sort(firsts.begin(), firsts.end(), [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) { return zyx(a) < zyx(b); });
  return firsts;
}

std::vector<FrontierCluster> GlobalFrontiers::clusters(const GlobalOccupancyGrid& grid, const Settled& settled) const {
  // Block by block in (z, y, x) order of their first cells, each block's cells in its own
  // order: the order FrontierTracker bins in, so both give the same centroids to the bit.
  Bins b = bins();
  std::vector<Candidate> candidates;
  for (const Eigen::Vector3i& first : blocksInOrder(grid)) {
    candidates.clear();
    blockCandidates(grid, first, candidates);
    for (const Candidate& c : candidates)
      if (isFrontier(c, settled)) b.add(c.cell);
  }
  return b.clusters();
}

void GlobalFrontiers::Bins::add(const Eigen::Vector3i& cell) {
  const Eigen::Vector3d center_W = (cell.cast<double>().array() + 0.5).matrix() * res_;
  const Eigen::Vector3i cube = (center_W / cube_).array().floor().cast<int>();
  const auto part = [](int v) { return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v + (1 << 20)) & 0x1FFFFFU); };
  const std::uint64_t key = part(cube.x()) | (part(cube.y()) << 21) | (part(cube.z()) << 42);
  const auto [it, inserted] = index_.try_emplace(key, bins_.size());
  if (inserted) bins_.push_back({cube, Eigen::Vector3d::Zero(), 0});
  Bin& bin = bins_[it->second];
  bin.sum += center_W;
  ++bin.cells;
}

std::vector<FrontierCluster> GlobalFrontiers::Bins::clusters() const {
  std::vector<const Bin*> order;
  order.reserve(bins_.size());
  for (const Bin& b : bins_) order.push_back(&b);
  std::sort(order.begin(), order.end(), [](const Bin* a, const Bin* b) { return zyx(a->cube) < zyx(b->cube); });
  std::vector<FrontierCluster> out;
  out.reserve(order.size());
  for (const Bin* b : order) out.push_back({b->sum / b->cells, b->cells});
  return out;
}

}  // namespace murmur::fulldata
