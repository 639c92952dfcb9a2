#include "robot_agent/planning/own_evidence.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/geometry/voxel_traversal.h"
#include "robot_agent/planning/trail_retreat.h"

namespace murmur::planning {
namespace {

int floorMod(int a, int n) {
  const int m = a % n;
  return m < 0 ? m + n : m;
}

}  // namespace

void OwnEvidence::Config::validate(config::Issues& issues) const {
  issues.check(resolution_m > 0.0, "resolution_m", "must be > 0");
  issues.check(size_xy_cells >= 8, "size_xy_cells", "must be >= 8");
  issues.check(size_z_cells >= 8, "size_z_cells", "must be >= 8");
  issues.check(max_range_m > 0.0, "max_range_m", "must be > 0");
  issues.check(2.0 * max_range_m < std::min(size_xy_cells, size_z_cells) * resolution_m + 1e-9, "max_range_m",
               "must be at most half the buffer's smallest extent (beams must not wrap onto themselves)");
  issues.check(pixel_stride >= 1, "pixel_stride", "must be >= 1");
  issues.check(window_s > 0.0, "window_s", "must be > 0");
}

OwnEvidence::OwnEvidence(Config config)
    : config_(config),
      slots_(static_cast<std::size_t>(config.size_xy_cells) * config.size_xy_cells * config.size_z_cells) {}

std::int64_t OwnEvidence::pack(const Eigen::Vector3i& c) {
  constexpr std::int64_t kBias = 1 << 20;
  return ((c.x() + kBias) << 42) | ((c.y() + kBias) << 21) | (c.z() + kBias);
}

Eigen::Vector3i OwnEvidence::cellOf(const Eigen::Vector3d& p_W) const {
  return (p_W / config_.resolution_m).array().floor().cast<int>();
}

std::size_t OwnEvidence::slotOf(const Eigen::Vector3i& c) const {
  const int n = config_.size_xy_cells;
  return static_cast<std::size_t>(floorMod(c.x(), n)) +
         static_cast<std::size_t>(n) * (static_cast<std::size_t>(floorMod(c.y(), n)) +
                                        static_cast<std::size_t>(n) * static_cast<std::size_t>(floorMod(c.z(), config_.size_z_cells)));
}

OwnEvidence::Slot& OwnEvidence::touch(const Eigen::Vector3i& c) {
  Slot& s = slots_[slotOf(c)];
  if (const std::int64_t key = pack(c); s.key != key) s = Slot{key};  // another world cell lived here: forget it
  return s;
}

const OwnEvidence::Slot* OwnEvidence::find(const Eigen::Vector3i& c) const {
  const Slot& s = slots_[slotOf(c)];
  return s.key == pack(c) ? &s : nullptr;
}

void OwnEvidence::traceBeam(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W, double length_m, bool hit,
                            float now_s) {
  const Eigen::Vector3d end_W = origin_W + dir_W * length_m;
  // World cells are unbounded: clip to the beam's own cells, a cell wider on each side (the walk
  // finds its first and last cells itself). A beam spans at most half the buffer (validate), so
  // its cells never wrap onto each other.
  const Eigen::Vector3i a = cellOf(origin_W);
  const Eigen::Vector3i b = cellOf(end_W);
  const geometry::CellBox box{a.cwiseMin(b) - Eigen::Vector3i::Ones(), a.cwiseMax(b) + 2 * Eigen::Vector3i::Ones()};
  const Eigen::Vector3i buffer(config_.size_xy_cells, config_.size_xy_cells, config_.size_z_cells);
  // Cells before the end are free; the end's cell is the hit (or free, for a beam that ran out of
  // range).
  const auto mark = [&](const geometry::CellStep<double>& c) {
    Slot& s = slots_[c.index];
    const std::int64_t key = pack({c.x, c.y, c.z});
    if (s.key != key) s = Slot{key};  // another world cell lived here: forget it
    (c.last && hit ? s.hit_s : s.free_s) = now_s;
  };
  geometry::traverseSegment(origin_W, end_W, config_.resolution_m, box, buffer, mark);
}

void OwnEvidence::integrate(const sensor::DepthImage& frame, double now_s) {
  if (!frame.valid()) return;
  const sensor::PinholeCamera& camera = frame.camera;
  const Eigen::Vector3d origin = frame.T_W_C.translation();
  const Eigen::Matrix3d R = frame.T_W_C.linear();
  const auto t = static_cast<float>(now_s);
  const int stride = config_.pixel_stride;
  for (int v = 0; v < camera.height; v += stride)
    for (int u = 0; u < camera.width; u += stride) {
      const Eigen::Vector3d ray_C = camera.ray_C(u, v);
      const std::uint16_t mm = frame.at(u, v);
      const double z = mm == 0 ? camera.max_range_m : 1e-3 * mm;  // depth along the optical axis
      const double range = z * ray_C.norm();
      const Eigen::Vector3d dir = R * ray_C.normalized();
      const bool hit = mm != 0 && range <= config_.max_range_m;
      traceBeam(origin, dir, std::min(range, config_.max_range_m), hit, t);
    }
}

void OwnEvidence::markFree(const Eigen::Vector3d& centre_W, double radius_m, double now_s) {
  const Eigen::Vector3i lo = cellOf(centre_W.array() - radius_m);
  const Eigen::Vector3i hi = cellOf(centre_W.array() + radius_m);
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x)
        if ((cellCentre({x, y, z}) - centre_W).norm() <= radius_m) touch({x, y, z}).free_s = static_cast<float>(now_s);
}

bool OwnEvidence::occupiedNear(const Eigen::Vector3d& p_W, double radius_m, double now_s) const {
  const double r2 = radius_m * radius_m;
  return anyCellInBox(p_W, Eigen::Vector3d::Constant(radius_m), [&](const Slot* s, const Eigen::Vector3d& off) {
    return s && off.squaredNorm() <= r2 && now_s - s->hit_s <= config_.window_s;
  });
}

double OwnEvidence::hitClearance(const Eigen::Vector3d& p_W, double radius_m, double now_s) const {
  double nearest2 = radius_m * radius_m;
  anyCellInBox(p_W, Eigen::Vector3d::Constant(radius_m), [&](const Slot* s, const Eigen::Vector3d& off) {
    if (s && now_s - s->hit_s <= config_.window_s) nearest2 = std::min(nearest2, off.squaredNorm());
    return false;
  });
  return std::sqrt(nearest2);
}

bool OwnEvidence::seenFree(const Eigen::Vector3d& p_W, double now_s) const { return freeAt(find(cellOf(p_W)), now_s); }

bool OwnEvidence::seenFreeAround(const Eigen::Vector3d& p_W, double radius_m, double half_height_m,
                                 double now_s) const {
  const double r2 = radius_m * radius_m;
  return seenFree(p_W, now_s) &&
         !anyCellInBox(p_W, Eigen::Vector3d(radius_m, radius_m, half_height_m),
                       [&](const Slot* s, const Eigen::Vector3d& off) {
                         return off.squaredNorm() <= r2 && std::abs(off.z()) <= half_height_m && !freeAt(s, now_s);
                       });
}

bool OwnEvidence::freeAt(const Slot* s, double now_s) const {
  return s && now_s - s->free_s <= config_.window_s && now_s - s->hit_s > config_.window_s;
}

Eigen::Vector3d OwnEvidence::cellCentre(const Eigen::Vector3i& cell) const {
  return (cell.cast<double>().array() + 0.5) * config_.resolution_m;
}

void EvidenceRule::validate(config::Issues& issues) const {
  issues.check(veto_radius_m >= 0.0, "veto_radius_m", "must be >= 0");
  issues.check(seen_free_radius_m >= 0.0, "seen_free_radius_m", "must be >= 0");
  issues.check(seen_free_half_height_m >= 0.0, "seen_free_half_height_m", "must be >= 0");
  issues.check(sample_interval_s > 0.0, "sample_interval_s", "must be > 0");
  issues.check(brake_step_m > 0.0, "brake_step_m", "must be > 0");
}

namespace {

/// The rule a body's sample must keep: its slice seen free, and no own hit nearer than the veto
/// radius or, for a body that already stands inside a hit's veto ball (the camera found the
/// surface after it came there), nearer than it stands at the start: it may hover, turn and
/// move away, never closer (an absolute veto would refuse even turning in place).
class BodyKeeps {
 public:
  BodyKeeps(const OwnEvidence& evidence, const EvidenceRule& rule, const Eigen::Vector3d& start_W, double now_s)
      : evidence_(evidence),
        rule_(rule),
        now_s_(now_s),
        // A hit nearer than this vetoes (the 2e-9 keep the start's own nearest hit out).
        veto_m_(std::min(rule.veto_radius_m, evidence.hitClearance(start_W, rule.veto_radius_m, now_s)) - 2e-9) {}

  bool operator()(const Eigen::Vector3d& p) const {
    if (rule_.require_seen_free &&
        !evidence_.seenFreeAround(p, rule_.seen_free_radius_m, rule_.seen_free_half_height_m, now_s_))
      return false;
    return !evidence_.occupiedNear(p, veto_m_, now_s_);
  }

 private:
  const OwnEvidence& evidence_;
  const EvidenceRule& rule_;
  double now_s_;
  double veto_m_;
};

}  // namespace

bool confirms(const OwnEvidence& evidence, const motion::PolySegment& segment, const EvidenceRule& rule, double now_s,
              double brake_mps2) {
  const BodyKeeps keeps(evidence, rule, segment.evaluate(0.0).position_m, now_s);
  const int n = std::max(1, static_cast<int>(std::ceil(segment.duration_s / rule.sample_interval_s)));
  for (int i = 0; i <= n; ++i)
    if (!keeps(segment.evaluate(segment.duration_s * i / n).position_m)) return false;
  // The next replan comes at the segment's end; without a plan then, the robot brakes from
  // there: the samples follow the very stop it would fly (brakeToRest), not an idealised one.
  const motion::FlatState end = segment.evaluate(segment.duration_s);
  const double speed = end.velocity_mps.norm();
  if (speed <= 0.0 || brake_mps2 <= 0.0) return true;
  const motion::PolyTrajectory stop = brakeToRest(end, 0.0, brake_mps2);
  // The stop never outruns its initial speed, so this many samples keep them brake_step_m apart.
  const int m = std::max(1, static_cast<int>(std::ceil(speed * stop.duration() / rule.brake_step_m)));
  for (int i = 1; i <= m; ++i)
    if (!keeps(stop.evaluate(stop.duration() * i / m)->position_m)) return false;
  return true;
}

bool confirmsWayBack(const OwnEvidence& evidence, const motion::PolySegment& segment, const EvidenceRule& rule,
                     double now_s) {
  // A flight from rest to rest: no stop after it to check.
  const BodyKeeps keeps(evidence, rule, segment.evaluate(0.0).position_m, now_s);
  const int n = std::max(1, static_cast<int>(std::ceil(segment.duration_s / rule.sample_interval_s)));
  for (int i = 0; i <= n; ++i)
    if (!keeps(segment.evaluate(segment.duration_s * i / n).position_m)) return false;
  return true;
}

}  // namespace murmur::planning
