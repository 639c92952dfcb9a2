#include "robot_agent/mapping/gmm/gmm_store.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace murmur::mapping {
namespace {

constexpr int kKeyBits = 21;
constexpr int kKeyBias = 1 << (kKeyBits - 1);
constexpr std::uint64_t kKeyMask = (std::uint64_t{1} << kKeyBits) - 1;

void sortById(std::vector<const GmmStore::Entry*>& v) {
  std::sort(v.begin(), v.end(), [](const GmmStore::Entry* a, const GmmStore::Entry* b) {
    return a->component.id < b->component.id;
  });
}

}  // namespace

void GmmStore::Config::validate(config::Issues& issues) const {
  issues.check(index_cell_m > 0.0F && std::isfinite(index_cell_m), "index_cell_m", "must be > 0");
  issues.check(sigma_extent > 0.0F && std::isfinite(sigma_extent), "sigma_extent", "must be > 0");
  issues.check(max_cells_per_component >= 1, "max_cells_per_component", "must be >= 1");
  issues.check(scan_cell_cost >= 0.0F && std::isfinite(scan_cell_cost), "scan_cell_cost", "must be >= 0");
}

GmmStore::GmmStore() : GmmStore(Config{}) {}

GmmStore::GmmStore(const Config& config) : config_(config) {
  [[maybe_unused]] config::Issues issues;
  config.validate(issues);
  assert(issues.empty() && "invalid GmmStore::Config");
}

bool GmmStore::isValid(const GaussianComponent& c) {
  if (!std::isfinite(c.support) || c.support < 0.0F) return false;
  if (!c.origin_W.allFinite() || !c.mean_W.allFinite() || !c.covariance.allFinite()) return false;
  const float scale = c.covariance.cwiseAbs().maxCoeff();
  if (!(scale > 0.0F)) return false;
  if (!c.covariance.isApprox(c.covariance.transpose(), 1e-4F)) return false;
  const Eigen::LLT<Eigen::Matrix3f> llt(c.covariance);
  if (llt.info() != Eigen::Success) return false;
  return (llt.matrixL().toDenseMatrix().diagonal().array() > 0.0F).all();
}

Aabb GmmStore::ellipsoidBox(const GaussianComponent& c, float sigma_extent) {
  // The k-sigma ellipsoid's extent along axis i is k * sqrt(Sigma_ii) (support function).
  const Eigen::Vector3f half = sigma_extent * c.covariance.diagonal().cwiseMax(0.0F).cwiseSqrt();
  return Aabb{c.mean_W - half, c.mean_W + half};
}

GmmStore::Entry GmmStore::makeEntry(const GaussianComponent& c) const {
  Entry e;
  e.component = c;
  e.component.covariance = 0.5F * (c.covariance + c.covariance.transpose());
  e.information = e.component.covariance.inverse();
  e.box_W = ellipsoidBox(e.component, config_.sigma_extent);
  e.beam_box_W = beamBox(e.component, config_.sigma_extent);
  return e;
}

Aabb GmmStore::beamBox(const GaussianComponent& c, float sigma_extent) {
  return ellipsoidBox(c, sigma_extent).merged(Aabb{c.origin_W, c.origin_W});
}

GmmStore::CellRange GmmStore::cellRange(const Aabb& box_W) const {
  const float inv = 1.0F / config_.index_cell_m;
  auto toCell = [&](float v) {
    const float c = std::floor(v * inv);
    return static_cast<int>(std::clamp(c, static_cast<float>(-kKeyBias + 1), static_cast<float>(kKeyBias - 1)));
  };
  CellRange r;
  for (int i = 0; i < 3; ++i) {
    r.min[i] = toCell(box_W.min_W[i]);
    r.max[i] = toCell(box_W.max_W[i]);
  }
  return r;
}

GmmStore::CellKey GmmStore::key(int x, int y, int z) {
  return ((static_cast<std::uint64_t>(x + kKeyBias) & kKeyMask) << (2 * kKeyBits)) |
         ((static_cast<std::uint64_t>(y + kKeyBias) & kKeyMask) << kKeyBits) |
         (static_cast<std::uint64_t>(z + kKeyBias) & kKeyMask);
}

void GmmStore::Scan::push(const Node& n) {
  box_W.push_back(n.entry.box_W);
  beam_box_W.push_back(n.entry.beam_box_W);
  node.push_back(&n);
}

void GmmStore::Scan::set(std::size_t slot, const Node& n) {
  box_W[slot] = n.entry.box_W;
  beam_box_W[slot] = n.entry.beam_box_W;
  node[slot] = &n;
}

const GmmStore::Node* GmmStore::Scan::erase(std::size_t slot) {
  const std::size_t last = size() - 1;
  const Node* moved = nullptr;
  if (slot != last) {
    box_W[slot] = box_W[last];
    beam_box_W[slot] = beam_box_W[last];
    node[slot] = node[last];
    moved = node[slot];
  }
  box_W.pop_back();
  beam_box_W.pop_back();
  node.pop_back();
  return moved;
}

void GmmStore::Scan::clear() {
  box_W.clear();
  beam_box_W.clear();
  node.clear();
}

std::size_t GmmStore::Scan::memoryBytes() const {
  return (box_W.capacity() + beam_box_W.capacity()) * sizeof(Aabb) + node.capacity() * sizeof(const Node*);
}

void GmmStore::indexAdd(const Entry& e) {
  const CellRange r = cellRange(e.box_W);
  const Eigen::Vector3i n = r.max - r.min + Eigen::Vector3i::Ones();
  if (static_cast<long long>(n.x()) * n.y() * n.z() > config_.max_cells_per_component) {
    oversized_.push_back(&e);
  } else {
    for (int z = r.min.z(); z <= r.max.z(); ++z)
      for (int y = r.min.y(); y <= r.max.y(); ++y)
        for (int x = r.min.x(); x <= r.max.x(); ++x) cells_[key(x, y, z)].push_back(&e);
  }
  const Eigen::Vector3f reach = (e.beam_box_W.max_W - e.box_W.max_W).cwiseMax(e.box_W.min_W - e.beam_box_W.min_W);
  max_beam_reach_m_ = max_beam_reach_m_.cwiseMax(reach);
}

void GmmStore::indexRemove(const Entry& e) {
  auto drop = [&e](std::vector<const Entry*>& v) {
    const auto it = std::find(v.begin(), v.end(), &e);
    if (it == v.end()) return false;
    *it = v.back();
    v.pop_back();
    return true;
  };
  if (drop(oversized_)) return;
  const CellRange r = cellRange(e.box_W);
  for (int z = r.min.z(); z <= r.max.z(); ++z)
    for (int y = r.min.y(); y <= r.max.y(); ++y)
      for (int x = r.min.x(); x <= r.max.x(); ++x) {
        const auto it = cells_.find(key(x, y, z));
        if (it == cells_.end()) continue;
        drop(it->second);
        if (it->second.empty()) cells_.erase(it);
      }
}

GmmStore::Status GmmStore::insert(const GaussianComponent& component) {
  if (!isValid(component)) return Status::kInvalidComponent;
  if (entries_.count(component.id) != 0) return Status::kDuplicateId;
  const auto [it, inserted] = entries_.emplace(component.id, Node{makeEntry(component), scan_.size()});
  indexAdd(it->second.entry);
  scan_.push(it->second);
  return Status::kOk;
}

GmmStore::Status GmmStore::update(const GaussianComponent& component) {
  if (!isValid(component)) return Status::kInvalidComponent;
  const auto it = entries_.find(component.id);
  if (it == entries_.end()) return Status::kUnknownId;
  Node& node = it->second;
  indexRemove(node.entry);
  node.entry = makeEntry(component);  // in place: the index's pointers stay valid
  indexAdd(node.entry);
  scan_.set(node.slot, node);
  return Status::kOk;
}

bool GmmStore::setSupport(ComponentId id, float support) {
  const auto it = entries_.find(id);
  if (it == entries_.end() || !std::isfinite(support) || support < 0.0F) return false;
  it->second.entry.component.support = support;
  return true;
}

bool GmmStore::addSupport(ComponentId id, float delta) {
  const auto it = entries_.find(id);
  if (it == entries_.end()) return false;
  return setSupport(id, it->second.entry.component.support + delta);
}

bool GmmStore::erase(ComponentId id) {
  const auto it = entries_.find(id);
  if (it == entries_.end()) return false;
  indexRemove(it->second.entry);
  const std::size_t slot = it->second.slot;
  if (const Node* moved = scan_.erase(slot)) entries_.at(moved->entry.component.id).slot = slot;
  entries_.erase(it);
  return true;
}

void GmmStore::clear() {
  entries_.clear();
  cells_.clear();
  oversized_.clear();
  scan_.clear();
  max_beam_reach_m_.setZero();
}

const GmmStore::Entry* GmmStore::find(ComponentId id) const {
  const auto it = entries_.find(id);
  return it == entries_.end() ? nullptr : &it->second.entry;
}

std::size_t GmmStore::memoryBytes() const {
  // Node-based maps: one node (value + next pointer + cached hash) per element plus buckets.
  std::size_t bytes = entries_.size() * (sizeof(std::pair<const ComponentId, Node>) + 2 * sizeof(void*));
  bytes += scan_.memoryBytes();
  bytes += entries_.bucket_count() * sizeof(void*);
  bytes += cells_.bucket_count() * sizeof(void*);
  for (const auto& [k, ids] : cells_) {
    bytes += sizeof(std::pair<const CellKey, std::vector<const Entry*>>) + 2 * sizeof(void*);
    bytes += ids.capacity() * sizeof(const Entry*);
  }
  bytes += oversized_.capacity() * sizeof(const Entry*);
  return bytes;
}

void GmmStore::collect(const Aabb& query_W, bool beam, std::vector<const Entry*>& out) const {
  out.clear();
  if (!query_W.min_W.allFinite() || !query_W.max_W.allFinite()) return;
  const Aabb search_W = beam ? Aabb{query_W.min_W - max_beam_reach_m_, query_W.max_W + max_beam_reach_m_} : query_W;
  auto consider = [&](const Entry* e) {
    if ((beam ? e->beam_box_W : e->box_W).intersects(query_W)) out.push_back(e);
  };
  const CellRange r = cellRange(search_W);
  const double cells = static_cast<double>(r.max.x() - r.min.x() + 1) * (r.max.y() - r.min.y() + 1) *
                       (r.max.z() - r.min.z() + 1);
  const double entries = static_cast<double>(scan_.size());
  if (cells > static_cast<double>(cells_.size()) || cells * config_.scan_cell_cost > entries) {
    // A query whose walk would visit more cells than the index holds, or cost more than testing
    // every entry once (every beam query of a slab: the search box grows by the longest beam,
    // ~10 m). The same result as walking the index, whose cells hold each entry once per cell
    // it spans (several visits per entry, then duplicates to sort away): an entry meeting the
    // query has a cell inside the search range. The boxes are read from scan_, contiguous; only
    // the entries that meet the query are touched, once (the sort compares their ids without
    // reading them again).
    const std::vector<Aabb>& boxes = beam ? scan_.beam_box_W : scan_.box_W;
    std::vector<std::pair<std::uint64_t, const Entry*>> met;
    for (std::size_t k = 0; k < boxes.size(); ++k)
      if (boxes[k].intersects(query_W)) {
        const Entry& e = scan_.node[k]->entry;
        met.emplace_back(e.component.id.value, &e);
      }
    std::sort(met.begin(), met.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    out.reserve(met.size());
    for (const auto& [id, e] : met) out.push_back(e);
    return;
  }
  {
    for (int z = r.min.z(); z <= r.max.z(); ++z)
      for (int y = r.min.y(); y <= r.max.y(); ++y)
        for (int x = r.min.x(); x <= r.max.x(); ++x) {
          const auto it = cells_.find(key(x, y, z));
          if (it == cells_.end()) continue;
          for (const Entry* e : it->second) consider(e);
        }
  }
  for (const Entry* e : oversized_) consider(e);
  sortById(out);
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

void GmmStore::queryBox(const Aabb& box_W, std::vector<const Entry*>& out) const { collect(box_W, false, out); }

void GmmStore::queryBeamBox(const Aabb& box_W, std::vector<const Entry*>& out) const { collect(box_W, true, out); }

std::vector<const GmmStore::Entry*> GmmStore::all() const {
  std::vector<const Entry*> out;
  out.reserve(scan_.size());
  for (const Node* n : scan_.node) out.push_back(&n->entry);
  sortById(out);
  return out;
}

}  // namespace murmur::mapping
