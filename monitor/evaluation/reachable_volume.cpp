#include "monitor/evaluation/reachable_volume.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <limits>

#include "world_sim/motion/collision_checker.h"

namespace murmur::monitor {

void ReachableVolume::Config::validate(murmur::config::Issues& issues) const {
  issues.check(radius_m > 0.0 && std::isfinite(radius_m), "radius_m", "must be > 0");
}

namespace {

// A triangle is dropped from a cube, or settles it as blocked, only when the Lipschitz bound
// clears the radius by this much: rounding can then never make a dropped triangle matter, and
// single cells are decided by the same expression as the brute-force oracle.
constexpr double kSlackM = 1e-9;
constexpr std::int32_t kUntouched = -1;  // directory: block not classified yet
constexpr std::int32_t kOutside = -2;    // directory: block has no cell inside the lattice and region
const double kSqrt3 = std::sqrt(3.0);

constexpr Face kFaces[] = {Face::kPlusX, Face::kMinusX, Face::kPlusY, Face::kMinusY, Face::kPlusZ, Face::kMinusZ};
constexpr int kFaceStep[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

}  // namespace

/// The working state of one computation (the per-block triangle lists, the blocks the flood
/// touched, its queue), turned into the compact ReachableVolume at the end.
class ReachableFlood {
 public:
  ReachableFlood(const scene::TriangleMesh& mesh, const CellLattice& lattice, const Eigen::AlignedBox3d& region,
                 const ReachableVolume::Config& config, std::stop_token stop)
      : mesh_(mesh), lattice_(lattice), region_(region), radius_m_(config.radius_m), stop_(std::move(stop)) {
    for (std::size_t a = 0; a < 3; ++a) block_dims_[a] = (lattice.dims[a] + kBlockSide - 1) / kBlockSide;
    block_count_ = static_cast<std::size_t>(block_dims_[0] * block_dims_[1] * block_dims_[2]);
    for (std::size_t a = 0; a < 3; ++a) regionRange(a);
    levels_.resize(4);
  }

  std::optional<ReachableVolume> run(std::span<const Eigen::Vector3d> seeds_W) {
    if (!binTriangles()) return std::nullopt;
    directory_.assign(block_count_, kUntouched);
    for (const Eigen::Vector3d& p : seeds_W) seed(p);
    std::size_t processed = 0;
    while (!queue_.empty()) {
      if ((++processed & 255U) == 0 && stop_.stop_requested()) return std::nullopt;
      const std::uint32_t w = queue_.front();
      queue_.pop_front();
      spread(w);
    }
    return finish();
  }

 private:
  struct Work {
    BlockBits free{};     // cells inside lattice and region whose centre is clear of every triangle
    BlockBits reached{};  // cells the flood reached
    std::uint32_t block = 0;
    bool all_free = false;  // free = the block's (box-shaped, so connected) valid cells
    bool queued = false;
  };

  std::size_t blockIndex(long bx, long by, long bz) const {
    return static_cast<std::size_t>(bx + block_dims_[0] * (by + block_dims_[1] * bz));
  }

  /// The first and last cell index along axis a whose centre is inside the region and the lattice.
  void regionRange(std::size_t a) {
    auto centre = [&](long i) { return lattice_.centre_W(a == 0 ? i : 0, a == 1 ? i : 0, a == 2 ? i : 0)[static_cast<int>(a)]; };
    long lo = 0, hi = lattice_.dims[a] - 1;
    while (lo <= hi && centre(lo) < region_.min()[static_cast<int>(a)]) ++lo;
    while (hi >= lo && centre(hi) > region_.max()[static_cast<int>(a)]) --hi;
    range_lo_[a] = lo;
    range_hi_[a] = hi;
  }

  double distance(std::uint32_t t, const Eigen::Vector3d& p) {
    ++stats_.distance_queries;
    return (motion::closestPointOnTriangle(p, mesh_.corner(t, 0), mesh_.corner(t, 1), mesh_.corner(t, 2)) - p).norm();
  }

  /// Calls f(block) for every block whose centre is within `reach` of triangle t.
  template <class F>
  void forEachBlockNear(std::size_t t, double reach, F&& f) {
    const double res = lattice_.resolution_m;
    Eigen::AlignedBox3d box;
    for (int k = 0; k < 3; ++k) box.extend(mesh_.corner(t, k));
    long lo[3], hi[3];
    for (std::size_t a = 0; a < 3; ++a) {
      const int ai = static_cast<int>(a);
      // Block b's cell centres average to origin + (8 b + 4) res.
      const double f_lo = ((box.min()[ai] - reach - lattice_.origin_W[ai]) / res - 0.5 * kBlockSide) / kBlockSide;
      const double f_hi = ((box.max()[ai] + reach - lattice_.origin_W[ai]) / res - 0.5 * kBlockSide) / kBlockSide;
      lo[a] = std::max(0L, static_cast<long>(std::ceil(std::max(f_lo, -1.0))));
      hi[a] = std::min(block_dims_[a] - 1, static_cast<long>(std::floor(std::min(f_hi, static_cast<double>(block_dims_[a])))));
      if (lo[a] > hi[a]) return;
    }
    for (long bz = lo[2]; bz <= hi[2]; ++bz)
      for (long by = lo[1]; by <= hi[1]; ++by)
        for (long bx = lo[0]; bx <= hi[0]; ++bx)
          if (distance(static_cast<std::uint32_t>(t), blockCentre(bx, by, bz)) <= reach) f(blockIndex(bx, by, bz));
  }

  /// Lists for every block the triangles within radius + half diagonal of its centre (CSR). Two
  /// passes (count, fill) rather than a list of pairs: twice the distances, half the memory.
  bool binTriangles() {
    const double reach = radius_m_ + 0.5 * (kBlockSide - 1) * lattice_.resolution_m * kSqrt3 + kSlackM;
    offsets_.assign(block_count_ + 1, 0);
    for (std::size_t t = 0; t < mesh_.triangleCount(); ++t) {
      if ((t & 4095U) == 0 && stop_.stop_requested()) return false;
      forEachBlockNear(t, reach, [&](std::size_t b) { ++offsets_[b + 1]; });
    }
    for (std::size_t b = 0; b < block_count_; ++b) offsets_[b + 1] += offsets_[b];
    triangles_.resize(offsets_.back());
    std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
    for (std::size_t t = 0; t < mesh_.triangleCount(); ++t) {
      if ((t & 4095U) == 0 && stop_.stop_requested()) return false;
      forEachBlockNear(t, reach, [&](std::size_t b) { triangles_[fill[b]++] = static_cast<std::uint32_t>(t); });
    }
    stats_.triangle_block_pairs = triangles_.size();
    notePeak(fill.capacity() * sizeof(std::uint32_t));
    return true;
  }

  Eigen::Vector3d blockCentre(long bx, long by, long bz) const {
    const double h = 0.5 * kBlockSide;
    return lattice_.origin_W + lattice_.resolution_m * Eigen::Vector3d(static_cast<double>(bx * kBlockSide) + h,
                                                                       static_cast<double>(by * kBlockSide) + h,
                                                                       static_cast<double>(bz * kBlockSide) + h);
  }

  /// The pool entry of block (bx, by, bz), classifying its cells on first touch; -1 when the block
  /// has no cell inside the lattice and the region.
  std::int32_t touch(long bx, long by, long bz) {
    const std::size_t b = blockIndex(bx, by, bz);
    if (directory_[b] != kUntouched) return directory_[b] == kOutside ? -1 : directory_[b];
    const long base[3] = {bx * kBlockSide, by * kBlockSide, bz * kBlockSide};
    int lo[3], hi[3];
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = static_cast<int>(std::clamp(range_lo_[a] - base[a], 0L, static_cast<long>(kBlockSide)));
      hi[a] = static_cast<int>(std::clamp(range_hi_[a] - base[a], -1L, static_cast<long>(kBlockSide - 1)));
    }
    const BlockBits valid = block_bits::boxMask(lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
    if (block_bits::empty(valid)) {
      directory_[b] = kOutside;
      return -1;
    }
    Work work;
    work.block = static_cast<std::uint32_t>(b);
    BlockBits blocked{};
    const std::span<const std::uint32_t> list(triangles_.data() + offsets_[b], offsets_[b + 1] - offsets_[b]);
    if (!list.empty()) classifyCube(base, {0, 0, 0}, kBlockSide, 0, list, lo, hi, blocked);
    for (std::size_t z = 0; z < 8; ++z) work.free[z] = valid[z] & ~blocked[z];
    work.all_free = work.free == valid;
    directory_[b] = static_cast<std::int32_t>(pool_.size());
    pool_.push_back(work);
    ++stats_.blocks_touched;
    return directory_[b];
  }

  /// Sets in `blocked` the cells of the cube (local corner l, `side` cells) within radius of a
  /// triangle of `candidates`, skipping cells outside the valid local box lo..hi.
  void classifyCube(const long base[3], std::array<int, 3> l, int side, std::size_t level, std::span<const std::uint32_t> candidates,
                    const int lo[3], const int hi[3], BlockBits& blocked) {
    for (std::size_t a = 0; a < 3; ++a)
      if (l[a] > hi[a] || l[a] + side - 1 < lo[a]) return;  // no valid cell in this cube
    if (side == 1) {
      const Eigen::Vector3d p = lattice_.centre_W(base[0] + l[0], base[1] + l[1], base[2] + l[2]);
      for (const std::uint32_t t : candidates) {
        if (distance(t, p) <= radius_m_) {
          blocked[static_cast<std::size_t>(l[2])] |= block_bits::bit(l[0], l[1]);
          return;
        }
      }
      return;
    }
    const double res = lattice_.resolution_m;
    const double h = 0.5 * side;
    const Eigen::Vector3d centre = lattice_.origin_W + res * Eigen::Vector3d(static_cast<double>(base[0] + l[0]) + h,
                                                                             static_cast<double>(base[1] + l[1]) + h,
                                                                             static_cast<double>(base[2] + l[2]) + h);
    const double half_diagonal_m = 0.5 * (side - 1) * res * kSqrt3;
    std::vector<std::uint32_t>& kept = levels_[level];
    kept.clear();
    for (const std::uint32_t t : candidates) {
      const double d = distance(t, centre);
      if (d < radius_m_ - half_diagonal_m - kSlackM) {  // every cell of the cube is within radius of t
        const BlockBits cube = block_bits::boxMask(l[0], l[0] + side - 1, l[1], l[1] + side - 1, l[2], l[2] + side - 1);
        for (std::size_t z = 0; z < 8; ++z) blocked[z] |= cube[z];
        return;
      }
      if (d <= radius_m_ + half_diagonal_m + kSlackM) kept.push_back(t);
    }
    if (kept.empty()) return;
    const int half = side / 2;
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx)
          classifyCube(base, {l[0] + dx * half, l[1] + dy * half, l[2] + dz * half}, half, level + 1, levels_[level], lo, hi, blocked);
  }

  /// Free state of one cell (classifying its block if needed).
  bool isFree(long i, long j, long k) {
    if (!lattice_.contains(i, j, k)) return false;
    const std::int32_t w = touch(i / kBlockSide, j / kBlockSide, k / kBlockSide);
    return w >= 0 && (pool_[static_cast<std::size_t>(w)].free[static_cast<std::size_t>(k % kBlockSide)] &
                      block_bits::bit(static_cast<int>(i % kBlockSide), static_cast<int>(j % kBlockSide))) != 0;
  }

  void seed(const Eigen::Vector3d& p_W) {
    // Far outside the lattice (or not a number): no cell of it is near, and no index is computed.
    const Eigen::Vector3d rel = (p_W - lattice_.origin_W) / lattice_.resolution_m;
    bool near = rel.allFinite();
    for (int a = 0; a < 3 && near; ++a) near = rel[a] > -2.0 && rel[a] < static_cast<double>(lattice_.dims[static_cast<std::size_t>(a)]) + 2.0;
    if (!near) {
      ++stats_.seeds_rejected;
      return;
    }
    const std::array<long, 3> c = lattice_.cellContaining(p_W);
    std::optional<std::array<long, 3>> start;
    if (isFree(c[0], c[1], c[2])) {
      start = c;
    } else {
      double best = std::numeric_limits<double>::infinity();
      for (long k = c[2] - 1; k <= c[2] + 1; ++k)
        for (long j = c[1] - 1; j <= c[1] + 1; ++j)
          for (long i = c[0] - 1; i <= c[0] + 1; ++i) {
            if (!isFree(i, j, k)) continue;
            const double d = (lattice_.centre_W(i, j, k) - p_W).squaredNorm();
            if (d < best) best = d, start = std::array<long, 3>{i, j, k};
          }
    }
    if (!start) {
      ++stats_.seeds_rejected;
      return;
    }
    ++stats_.seeds_used;
    const auto [i, j, k] = *start;
    const auto w = static_cast<std::size_t>(touch(i / kBlockSide, j / kBlockSide, k / kBlockSide));
    pool_[w].reached[static_cast<std::size_t>(k % kBlockSide)] |=
        block_bits::bit(static_cast<int>(i % kBlockSide), static_cast<int>(j % kBlockSide));
    enqueue(w);
  }

  void enqueue(std::size_t w) {
    if (pool_[w].queued) return;
    pool_[w].queued = true;
    queue_.push_back(static_cast<std::uint32_t>(w));
  }

  /// Floods block w from its reached cells, then hands the cells on its faces to its neighbours.
  void spread(std::uint32_t w) {
    Work& work = pool_[w];
    work.queued = false;
    if (work.all_free) work.reached = work.free;
    else block_bits::floodWithin(work.reached, work.free);
    const BlockBits reached = work.reached;  // pool_ may grow below
    const std::size_t b = work.block;
    const long bxyz[3] = {static_cast<long>(b % static_cast<std::size_t>(block_dims_[0])),
                          static_cast<long>((b / static_cast<std::size_t>(block_dims_[0])) % static_cast<std::size_t>(block_dims_[1])),
                          static_cast<long>(b / static_cast<std::size_t>(block_dims_[0] * block_dims_[1]))};
    for (std::size_t f = 0; f < 6; ++f) {
      const long n[3] = {bxyz[0] + kFaceStep[f][0], bxyz[1] + kFaceStep[f][1], bxyz[2] + kFaceStep[f][2]};
      if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= block_dims_[0] || n[1] >= block_dims_[1] || n[2] >= block_dims_[2]) continue;
      const BlockBits across = block_bits::acrossFace(reached, kFaces[f]);
      if (block_bits::empty(across)) continue;
      const std::int32_t q = touch(n[0], n[1], n[2]);
      if (q < 0) continue;
      Work& next = pool_[static_cast<std::size_t>(q)];
      bool grew = false;
      for (std::size_t z = 0; z < 8; ++z) {
        const std::uint64_t incoming = across[z] & next.free[z] & ~next.reached[z];
        next.reached[z] |= incoming;
        grew = grew || incoming != 0;
      }
      if (grew) enqueue(static_cast<std::size_t>(q));
    }
  }

  std::optional<ReachableVolume> finish() {
    ReachableVolume out;
    out.lattice_ = lattice_;
    out.block_dims_ = block_dims_;
    out.directory_.assign(block_count_, -1);
    for (const Work& work : pool_) {
      if (block_bits::empty(work.reached)) continue;
      out.directory_[work.block] = static_cast<std::int32_t>(out.bits_.size());
      out.bits_.push_back(work.reached);
      out.block_of_.push_back(work.block);
      out.cell_count_ += static_cast<std::size_t>(block_bits::count(work.reached));
    }
    stats_.blocks_reachable = out.bits_.size();
    stats_.kept_bytes = out.directory_.capacity() * sizeof(std::int32_t) + out.bits_.capacity() * sizeof(BlockBits) +
                        out.block_of_.capacity() * sizeof(std::uint32_t);
    // The flood's containers and the kept set coexist here: the largest moment after binning.
    notePeak(directory_.capacity() * sizeof(std::int32_t) + pool_.capacity() * sizeof(Work) + stats_.kept_bytes);
    out.stats_ = stats_;
    return out;
  }

  /// Records a moment's memory: the lists (always alive) plus `extra` bytes.
  void notePeak(std::size_t extra) {
    const std::size_t lists = offsets_.capacity() * sizeof(std::uint32_t) + triangles_.capacity() * sizeof(std::uint32_t);
    stats_.peak_bytes = std::max(stats_.peak_bytes, lists + extra);
  }

  const scene::TriangleMesh& mesh_;
  const CellLattice& lattice_;
  const Eigen::AlignedBox3d region_;
  const double radius_m_;
  std::stop_token stop_;
  std::array<long, 3> block_dims_{};
  std::size_t block_count_ = 0;
  std::array<long, 3> range_lo_{}, range_hi_{};  // cells whose centre is in the region, per axis
  std::vector<std::uint32_t> offsets_;    // CSR: block b's triangles are triangles_[offsets_[b] .. offsets_[b + 1])
  std::vector<std::uint32_t> triangles_;
  std::vector<std::int32_t> directory_;   // per block: pool_ index, kUntouched or kOutside
  std::vector<Work> pool_;
  std::deque<std::uint32_t> queue_;
  std::vector<std::vector<std::uint32_t>> levels_;  // the kept triangles per subdivision level
  ReachableStats stats_;
};

std::optional<ReachableVolume> ReachableVolume::compute(const scene::TriangleMesh& mesh_W, const CellLattice& lattice,
                                                        const Eigen::AlignedBox3d& region_W, std::span<const Eigen::Vector3d> seeds_W,
                                                        const Config& config, std::stop_token stop) {
  murmur::config::Issues issues;
  config.validate(issues);
  if (!issues.empty() || lattice.resolution_m <= 0.0) std::abort();  // contract: callers validate first
  if (mesh_W.triangleCount() > std::numeric_limits<std::uint32_t>::max()) std::abort();
  ReachableFlood flood(mesh_W, lattice, region_W, config, std::move(stop));
  return flood.run(seeds_W);
}

bool ReachableVolume::containsCell(long i, long j, long k) const {
  if (!lattice_.contains(i, j, k)) return false;
  const std::size_t b = static_cast<std::size_t>(i / kBlockSide + block_dims_[0] * (j / kBlockSide + block_dims_[1] * (k / kBlockSide)));
  const std::int32_t n = directory_[b];
  return n >= 0 && (bits_[static_cast<std::size_t>(n)][static_cast<std::size_t>(k % kBlockSide)] &
                    block_bits::bit(static_cast<int>(i % kBlockSide), static_cast<int>(j % kBlockSide))) != 0;
}

bool ReachableVolume::contains(std::size_t cell_index) const {
  if (cell_index >= lattice_.cellCount()) return false;
  const std::array<long, 3> c = lattice_.cellOf(cell_index);
  return containsCell(c[0], c[1], c[2]);
}

}  // namespace murmur::monitor
