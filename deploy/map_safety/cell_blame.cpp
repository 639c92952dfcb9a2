#include "deploy/map_safety/cell_blame.h"

#include <algorithm>
#include <cmath>

namespace murmur::map_safety {
namespace {

// True if the segment a -> b meets the closed box [lo, hi] (slab method).
bool segmentMeetsBox(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  float t0 = 0.0F, t1 = 1.0F;
  for (int i = 0; i < 3; ++i) {
    const float d = b[i] - a[i];
    if (std::abs(d) < 1e-12F) {
      if (a[i] < lo[i] || a[i] > hi[i]) return false;
      continue;
    }
    float ta = (lo[i] - a[i]) / d, tb = (hi[i] - a[i]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

std::vector<CellBlame> blameCell(const mapping::GmmStore& store, const mapping::McRayTracer::Config& mc, float resolution_m,
                                 std::uint64_t seed, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3f lo = (p_W.cast<float>() / resolution_m).array().floor().matrix() * resolution_m;
  const Eigen::Vector3f hi = lo.array() + resolution_m;
  std::vector<const mapping::GmmStore::Entry*> entries;
  store.queryBeamBox(mapping::Aabb{lo, hi}, entries);
  const mapping::McRayTracer tracer(mc);
  std::vector<CellBlame> out;
  std::vector<Eigen::Vector3f> samples;
  for (const mapping::GmmStore::Entry* e : entries) {
    const mapping::GaussianComponent& c = e->component;
    samples.clear();
    tracer.sample(c, seed, samples);
    CellBlame blame{c, 0, 0};
    for (const Eigen::Vector3f& s : samples) {
      if (!segmentMeetsBox(c.origin_W, s, lo, hi)) continue;
      const bool ends_here = (s.array() >= lo.array()).all() && (s.array() < hi.array()).all();
      (ends_here && c.in_range ? blame.hits : blame.misses) += 1;
    }
    if (blame.misses + blame.hits > 0) out.push_back(blame);
  }
  std::sort(out.begin(), out.end(), [](const CellBlame& a, const CellBlame& b) {
    return a.misses != b.misses ? a.misses > b.misses : a.component.id.value < b.component.id.value;
  });
  return out;
}

}  // namespace murmur::map_safety
