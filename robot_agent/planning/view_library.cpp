#include "robot_agent/planning/view_library.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

namespace murmur::planning {
namespace {

// Total order of records of one id: the version (stamp, writer, removed), then the content so
// that two different writes with the same version still merge to the same winner everywhere.
auto key(const ViewLibrary::Record& r) {
  const LibraryView& v = r.view;
  return std::make_tuple(r.stamp_ns, r.writer, r.removed, v.gain_nats, v.pose.position_W.x(), v.pose.position_W.y(),
                         v.pose.position_W.z(), v.pose.yaw_rad);
}

ViewLibrary::Record tombstone(ViewId id, std::uint64_t stamp_ns, std::uint16_t writer) {
  ViewLibrary::Record r;
  r.view.id = id;
  r.stamp_ns = stamp_ns;
  r.writer = writer;
  r.removed = true;
  return r;
}

/// |a - b| wrapped to [0, pi].
double yawDifference(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * std::numbers::pi)); }

double distanceToBox(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm();
}

}  // namespace

void ViewLibrary::Config::validate(config::Issues& issues) const {
  issues.check(eps_view_nats > 0.0, "eps_view_nats", "must be > 0");
  issues.check(eps_novelty_nats >= 0.0, "eps_novelty_nats", "must be >= 0");
  issues.check(n_budget >= 0, "n_budget", "must be >= 0");
  issues.check(view_margin_m >= 0.0, "view_margin_m", "must be >= 0");
  issues.check(novelty_radius_m >= 0.0, "novelty_radius_m", "must be >= 0");
  issues.check(max_novelty_views >= 0, "max_novelty_views", "must be >= 0");
  issues.check(min_relative_change >= 0.0, "min_relative_change", "must be >= 0");
  issues.check(visit_radius_m >= 0.0, "visit_radius_m", "must be >= 0");
  issues.check(visit_yaw_rad >= 0.0, "visit_yaw_rad", "must be >= 0");
}

ViewLibrary::ViewLibrary(Config config, std::uint16_t robot, std::uint16_t incarnation)
    : config_(config), robot_(robot), incarnation_(incarnation) {}

bool ViewLibrary::apply(const Record& record) {
  const auto [it, inserted] = records_.try_emplace(record.view.id.value, record);
  if (inserted) return true;
  if (key(it->second) < key(record)) {
    it->second = record;
    return true;
  }
  return false;
}

int ViewLibrary::merge(const ViewLibraryDelta& delta) {
  int changed = 0;
  for (const LibraryView& v : delta.upsert) {
    // Nothing a peer sends may corrupt the library: skip non-finite views.
    if (!v.pose.position_W.allFinite() || !std::isfinite(v.pose.yaw_rad) || !std::isfinite(v.gain_nats)) continue;
    changed += apply(Record{v, delta.stamp_ns, delta.robot, false}) ? 1 : 0;
  }
  for (const ViewId id : delta.removed) changed += apply(tombstone(id, delta.stamp_ns, delta.robot)) ? 1 : 0;
  return changed;
}

ViewLibraryDelta ViewLibrary::consumeVisited(const std::vector<ViewPose>& poses, std::uint64_t stamp_ns) {
  ViewLibraryDelta delta;
  delta.robot = robot_;
  delta.incarnation = incarnation_;
  delta.stamp_ns = stamp_ns;
  const double r2 = config_.visit_radius_m * config_.visit_radius_m;
  std::vector<LibraryView> taken;
  for (const auto& [id, rec] : records_) {
    if (rec.removed) continue;
    for (const ViewPose& p : poses)
      if ((p.position_W - rec.view.pose.position_W).squaredNorm() <= r2 &&
          yawDifference(p.yaw_rad, rec.view.pose.yaw_rad) <= config_.visit_yaw_rad) {
        taken.push_back(rec.view);
        break;
      }
  }
  for (const LibraryView& v : taken)
    if (apply(tombstone(v.id, stamp_ns, robot_))) {
      delta.removed.push_back(v.id);
      taken_.push_back(v.pose);
    }
  if (!delta.empty()) delta.seq = next_seq_++;
  return delta;
}

bool ViewLibrary::visited(const ViewPose& pose) const {
  const double r2 = config_.visit_radius_m * config_.visit_radius_m;
  return std::any_of(taken_.begin(), taken_.end(), [&](const ViewPose& t) {
    return (t.position_W - pose.position_W).squaredNorm() <= r2 && yawDifference(t.yaw_rad, pose.yaw_rad) <= config_.visit_yaw_rad;
  });
}

bool ViewLibrary::inLocalMap(const GridSnapshot& grid, const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d lo = grid.origin_W.array() + config_.view_margin_m;
  const Eigen::Vector3d hi = (grid.origin_W + grid.dims.cast<double>() * grid.resolution_m).array() - config_.view_margin_m;
  return (p_W.array() >= lo.array()).all() && (p_W.array() < hi.array()).all();
}

std::vector<const LibraryView*> ViewLibrary::nearbyViews(const GridSnapshot& grid, const Eigen::Vector3d& p_W) const {
  std::vector<std::pair<double, const LibraryView*>> near;
  const double r2 = config_.novelty_radius_m * config_.novelty_radius_m;
  for (const auto& [id, rec] : records_) {
    if (rec.removed || !inLocalMap(grid, rec.view.pose.position_W)) continue;
    const double d2 = (rec.view.pose.position_W - p_W).squaredNorm();
    if (d2 <= r2) near.emplace_back(d2, &rec.view);
  }
  // Nearest first, ties by id (records_ order, kept by the stable sort): deterministic.
  std::stable_sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (near.size() > static_cast<std::size_t>(config_.max_novelty_views))
    near.resize(static_cast<std::size_t>(config_.max_novelty_views));
  std::vector<const LibraryView*> out;
  for (const auto& n : near) out.push_back(n.second);
  return out;
}

ViewLibrary::CandidateCheck ViewLibrary::checkCandidate(const GridSnapshot& grid, InformationReward& information,
                                                        const ViewPose& pose) const {
  CandidateCheck check;
  check.gain_nats = information.view(grid, pose);
  if (check.gain_nats < config_.eps_view_nats) return check;
  const std::vector<const LibraryView*> near = nearbyViews(grid, pose.position_W);
  check.nearby_views = static_cast<int>(near.size());
  if (near.empty()) {
    check.novelty_nats = check.gain_nats;
  } else {
    // Line 15 of Algorithm 1: R(near + x) - R(near). The sequence reward is cumulative in
    // order, so with x last this difference is exactly x's share (x given the nearby views).
    std::vector<ViewPose> poses;
    for (const LibraryView* v : near) poses.push_back(v->pose);
    poses.push_back(pose);
    std::vector<double> gains;
    information.sequence(grid, poses, &gains);
    check.novelty_nats = gains.back();
  }
  check.accepted = check.novelty_nats >= config_.eps_novelty_nats;
  return check;
}

ViewLibraryDelta ViewLibrary::update(const GridSnapshot& grid, const SafeSet& safe, InformationReward& information,
                                     std::uint64_t stamp_ns, std::mt19937_64& rng, UpdateStats* stats_out) {
  UpdateStats stats;
  ViewLibraryDelta delta;
  delta.robot = robot_;
  delta.incarnation = incarnation_;
  delta.stamp_ns = stamp_ns;
  const auto remove = [&](ViewId id) {
    if (apply(tombstone(id, stamp_ns, robot_))) {
      delta.removed.push_back(id);
      ++stats.removed_below_threshold;
    }
  };
  const auto upsert = [&](const LibraryView& v) {
    if (!apply(Record{v, stamp_ns, robot_, false})) return false;
    delta.upsert.push_back(v);
    return true;
  };

  // Lines 2-5: filter views whose stored value is below eps_view.
  std::vector<ViewId> low;
  for (const auto& [id, rec] : records_)
    if (!rec.removed && rec.view.gain_nats < config_.eps_view_nats) low.push_back(rec.view.id);
  for (const ViewId id : low) remove(id);

  // Lines 6-9: re-evaluate the views in the local map. A view that falls below eps_view is
  // removed now rather than at the next update (same outcome, one message fewer).
  std::vector<LibraryView> near;
  for (const auto& [id, rec] : records_)
    if (!rec.removed && inLocalMap(grid, rec.view.pose.position_W)) near.push_back(rec.view);
  for (LibraryView v : near) {
    const double g = information.view(grid, v.pose);
    ++stats.reevaluated;
    if (g < config_.eps_view_nats) {
      remove(v.id);
    } else if (std::abs(g - v.gain_nats) > config_.min_relative_change * std::max(v.gain_nats, config_.eps_view_nats)) {
      v.gain_nats = g;
      stats.republished += upsert(v) ? 1 : 0;
    }
  }

  // Lines 10-16: sample candidates uniformly in the safe cells of the local map.
  std::vector<std::int64_t> cells;
  const int samples = config_.n_budget - static_cast<int>(near.size());
  if (samples > 0) {
    // Cells whose centre may lie in the local map; inLocalMap() below decides exactly.
    const int m = std::max(0, static_cast<int>(std::floor(config_.view_margin_m / grid.resolution_m - 0.5)));
    const auto lo = [&](int) { return m; };
    const auto hi = [&](int axis) { return grid.dims[axis] - m; };
    Eigen::Vector3i c;
    for (c.z() = lo(2); c.z() < hi(2); ++c.z())
      for (c.y() = lo(1); c.y() < hi(1); ++c.y())
        for (c.x() = lo(0); c.x() < hi(0); ++c.x()) {
          const std::int64_t i = grid.linear(c);
          if (safe.isSafeCell(i) && inLocalMap(grid, grid.cellCenter_W(c))) cells.push_back(i);
        }
  }
  if (!cells.empty()) {
    std::uniform_int_distribution<std::size_t> pick(0, cells.size() - 1);
    std::uniform_real_distribution<double> jitter(-0.5, 0.5);
    std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
    for (int s = 0; s < samples; ++s) {
      const Eigen::Vector3i c = grid.unlinear(cells[pick(rng)]);
      ViewPose pose;
      const Eigen::Vector3d offset(jitter(rng), jitter(rng), jitter(rng));
      pose.position_W = grid.cellCenter_W(c) + offset * (0.999 * grid.resolution_m);  // stays in the cell
      pose.yaw_rad = yaw(rng);
      ++stats.sampled;
      if (visited(pose)) {  // a view taken from here already: what remains cannot be seen from it
        ++stats.rejected_visited;
        continue;
      }
      const CandidateCheck check = checkCandidate(grid, information, pose);
      if (check.gain_nats < config_.eps_view_nats) {
        ++stats.rejected_low;
      } else if (!check.accepted) {
        ++stats.rejected_novelty;
      } else {
        const LibraryView v{ViewId::make(robot_, incarnation_, next_counter_++), pose, check.gain_nats};
        stats.accepted += upsert(v) ? 1 : 0;
      }
    }
  }
  if (!delta.empty()) delta.seq = next_seq_++;
  if (stats_out) *stats_out = stats;
  return delta;
}

std::size_t ViewLibrary::size() const {
  return static_cast<std::size_t>(
      std::count_if(records_.begin(), records_.end(), [](const auto& kv) { return !kv.second.removed; }));
}

std::vector<LibraryView> ViewLibrary::views() const {
  std::vector<LibraryView> out;
  for (const auto& [id, rec] : records_)
    if (!rec.removed) out.push_back(rec.view);
  return out;
}

std::vector<ViewLibrary::Record> ViewLibrary::records() const {
  std::vector<Record> out;
  out.reserve(records_.size());
  for (const auto& [id, rec] : records_) out.push_back(rec);
  return out;
}

std::optional<LibraryView> ViewLibrary::find(ViewId id) const {
  const auto it = records_.find(id.value);
  if (it == records_.end() || it->second.removed) return std::nullopt;
  return it->second.view;
}

std::vector<LibraryView> ViewLibrary::viewsInBox(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W) const {
  std::vector<LibraryView> out;
  for (const auto& [id, rec] : records_)
    if (!rec.removed && distanceToBox(rec.view.pose.position_W, min_W, max_W) == 0.0) out.push_back(rec.view);
  return out;
}

std::vector<LibraryView> ViewLibrary::nearestOutsideBox(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W,
                                                        std::size_t k) const {
  std::vector<std::pair<double, LibraryView>> outside;
  for (const auto& [id, rec] : records_) {
    if (rec.removed) continue;
    const double d = distanceToBox(rec.view.pose.position_W, min_W, max_W);
    if (d > 0.0) outside.emplace_back(d, rec.view);
  }
  std::stable_sort(outside.begin(), outside.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<LibraryView> out;
  for (std::size_t i = 0; i < outside.size() && i < k; ++i) out.push_back(outside[i].second);
  return out;
}

}  // namespace murmur::planning
