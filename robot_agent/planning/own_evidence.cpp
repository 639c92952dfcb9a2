#include "robot_agent/planning/own_evidence.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  const double h = config_.resolution_m;
  Eigen::Vector3i cell = cellOf(origin_W);
  const Eigen::Vector3i last = cellOf(origin_W + dir_W * length_m);
  const int n_xy = config_.size_xy_cells;
  const int dims[3] = {n_xy, n_xy, config_.size_z_cells};
  const std::size_t slot_stride[3] = {1, static_cast<std::size_t>(n_xy), static_cast<std::size_t>(n_xy) * n_xy};
  constexpr std::int64_t kKeyStride[3] = {std::int64_t{1} << 42, std::int64_t{1} << 21, 1};
  // The walk keeps its buffer coordinates and key incrementally (no modulo or packing per cell).
  Eigen::Vector3i slot_c(floorMod(cell.x(), dims[0]), floorMod(cell.y(), dims[1]), floorMod(cell.z(), dims[2]));
  std::size_t slot = slot_c.x() + slot_stride[1] * slot_c.y() + slot_stride[2] * slot_c.z();
  std::int64_t key = pack(cell);
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (dir_W[a] > 0.0) {
      step[a] = 1;
      t_max[a] = ((cell[a] + 1) * h - origin_W[a]) / dir_W[a];
      t_delta[a] = h / dir_W[a];
    } else if (dir_W[a] < 0.0) {
      step[a] = -1;
      t_max[a] = (cell[a] * h - origin_W[a]) / dir_W[a];
      t_delta[a] = -h / dir_W[a];
    } else {
      step[a] = 0;
      t_max[a] = kInf;
      t_delta[a] = kInf;
    }
  }
  const auto mark = [&](bool as_hit) {
    Slot& s = slots_[slot];
    if (s.key != key) s = Slot{key};  // another world cell lived here: forget it
    (as_hit ? s.hit_s : s.free_s) = now_s;
  };
  // Cells before the end are free; the end's cell is the hit (or free, for a beam that ran
  // out of range).
  const int max_steps = 3 * static_cast<int>(std::ceil(length_m / h)) + 3;
  for (int i = 0; i < max_steps && cell != last; ++i) {
    mark(false);
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    if (t_max[a] > length_m) break;
    cell[a] += step[a];
    key += step[a] * kKeyStride[a];
    slot_c[a] += step[a];
    if (slot_c[a] == dims[a]) {
      slot_c[a] = 0;
      slot -= slot_stride[a] * (dims[a] - 1);
    } else if (slot_c[a] < 0) {
      slot_c[a] = dims[a] - 1;
      slot += slot_stride[a] * (dims[a] - 1);
    } else {
      slot = step[a] > 0 ? slot + slot_stride[a] : slot - slot_stride[a];
    }
    t_max[a] += t_delta[a];
  }
  Slot& end = touch(last);
  if (hit) end.hit_s = now_s;
  else end.free_s = now_s;
}

void OwnEvidence::integrate(const DepthImage& frame, double now_s) {
  if (frame.width <= 0 || frame.height <= 0 || frame.fx <= 0.0 || frame.fy <= 0.0 ||
      frame.depth_mm.size() != static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height))
    return;
  const Eigen::Vector3d origin = frame.T_W_C.translation();
  const Eigen::Matrix3d R = frame.T_W_C.linear();
  const auto t = static_cast<float>(now_s);
  const int stride = config_.pixel_stride;
  for (int v = 0; v < frame.height; v += stride)
    for (int u = 0; u < frame.width; u += stride) {
      const Eigen::Vector3d ray_C((u + 0.5 - frame.cx) / frame.fx, (v + 0.5 - frame.cy) / frame.fy, 1.0);
      const std::uint16_t mm = frame.depth_mm[static_cast<std::size_t>(v) * frame.width + u];
      const double z = mm == 0 ? frame.max_range_m : 1e-3 * mm;  // depth along the optical axis
      const double range = z * ray_C.norm();
      const Eigen::Vector3d dir = R * ray_C.normalized();
      const bool hit = mm != 0 && range <= config_.max_range_m;
      traceBeam(origin, dir, std::min(range, config_.max_range_m), hit, t);
    }
}

void OwnEvidence::markFree(const Eigen::Vector3d& centre_W, double radius_m, double now_s) {
  const double h = config_.resolution_m;
  const Eigen::Vector3i lo = cellOf(centre_W.array() - radius_m);
  const Eigen::Vector3i hi = cellOf(centre_W.array() + radius_m);
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3d c = (Eigen::Vector3d(x, y, z).array() + 0.5) * h;
        if ((c - centre_W).norm() <= radius_m) touch({x, y, z}).free_s = static_cast<float>(now_s);
      }
}

bool OwnEvidence::occupiedNear(const Eigen::Vector3d& p_W, double radius_m, double now_s) const {
  const double h = config_.resolution_m;
  const Eigen::Vector3i lo = cellOf(p_W.array() - radius_m);
  const Eigen::Vector3i hi = cellOf(p_W.array() + radius_m);
  const double r2 = radius_m * radius_m;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Slot* s = find({x, y, z});
        if (!s || now_s - s->hit_s > config_.window_s) continue;
        const Eigen::Vector3d c = (Eigen::Vector3d(x, y, z).array() + 0.5) * h;
        if ((c - p_W).squaredNorm() <= r2) return true;
      }
  return false;
}

bool OwnEvidence::seenFree(const Eigen::Vector3d& p_W, double now_s) const {
  const Slot* s = find(cellOf(p_W));
  return s && now_s - s->free_s <= config_.window_s && now_s - s->hit_s > config_.window_s;
}

void EvidenceRule::validate(config::Issues& issues) const {
  issues.check(veto_radius_m >= 0.0, "veto_radius_m", "must be >= 0");
  issues.check(sample_interval_s > 0.0, "sample_interval_s", "must be > 0");
  issues.check(brake_step_m > 0.0, "brake_step_m", "must be > 0");
}

bool confirms(const OwnEvidence& evidence, const motion::PolySegment& segment, const EvidenceRule& rule, double now_s,
              double brake_mps2) {
  const auto keeps = [&](const Eigen::Vector3d& p) {
    if (rule.require_seen_free && !evidence.seenFree(p, now_s)) return false;
    return !evidence.occupiedNear(p, rule.veto_radius_m, now_s);
  };
  const int n = std::max(1, static_cast<int>(std::ceil(segment.duration_s / rule.sample_interval_s)));
  for (int i = 0; i <= n; ++i)
    if (!keeps(segment.evaluate(segment.duration_s * i / n).position_m)) return false;
  // The next replan comes at the segment's end; without a plan then, the robot brakes from
  // there straight on along its velocity for v^2 / (2 a).
  const motion::FlatState end = segment.evaluate(segment.duration_s);
  const double speed = end.velocity_mps.norm();
  if (speed <= 0.0 || brake_mps2 <= 0.0) return true;
  const double stop_m = speed * speed / (2.0 * brake_mps2);
  const Eigen::Vector3d dir = end.velocity_mps / speed;
  for (double d = rule.brake_step_m; d < stop_m + rule.brake_step_m; d += rule.brake_step_m)
    if (!keeps(end.position_m + dir * std::min(d, stop_m))) return false;
  return true;
}

}  // namespace murmur::planning
