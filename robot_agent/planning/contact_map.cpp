#include "robot_agent/planning/contact_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace murmur::planning {
namespace {
constexpr double kSampleS = 0.02;       // resolution of the search for the stop along the plan
constexpr double kSameWayCos = 0.99;    // two contacts at one stop within ~8 deg are one
constexpr double kOneWayNorm = 0.5;     // contacts at one stop whose mean direction is shorter than this cancel
}  // namespace

void ContactMap::Config::validate(config::Issues& issues) const {
  issues.check(body_radius_m >= 0.0, "body_radius_m", "must be >= 0 (0: off)");
  issues.check(reach_m > 0.0, "reach_m", "must be > 0");
  issues.check(stale_m > 0.0, "stale_m", "must be > 0");
  issues.check(lag_s > 0.0, "lag_s", "must be > 0");
  issues.check(lag_min_m > 0.0 && lag_min_m <= stale_m, "lag_min_m", "must be in (0, stale_m]");
  issues.check(search_back_s > 0.0, "search_back_s", "must be > 0");
  issues.check(back_off_m >= 0.0, "back_off_m", "must be >= 0 (0: no straight back-off)");
}

ContactMap::ContactMap(Config config) : config_(config) {}

bool ContactMap::observe(const motion::PolyTrajectory& plan, const Eigen::Vector3d& position_W, double now_s) {
  if (config_.body_radius_m <= 0.0) return false;
  const double t_end = std::min(now_s, plan.endTime());
  const std::optional<motion::FlatState> expected = plan.evaluate(t_end);
  if (!expected) return false;
  const double offset = (expected->position_m - position_W).norm();
  if (offset <= config_.lag_min_m) return false;  // on its plan
  // Where along the plan the robot stopped: the plan's sample nearest to it.
  double best = std::numeric_limits<double>::infinity();
  std::optional<motion::FlatState> stop;
  double t_stop = 0.0;
  for (double t = std::max(plan.startTime(), t_end - config_.search_back_s); t <= t_end + 1e-9; t += kSampleS) {
    const std::optional<motion::FlatState> s = plan.evaluate(t);
    if (!s) continue;
    if (const double d = (s->position_m - position_W).norm(); d < best) {
      best = d;
      stop = s;
      t_stop = t;
    }
  }
  if (!stop || best > config_.stale_m) return false;  // not on its plan at all: no contact to place
  if (offset <= config_.stale_m && t_end - t_stop < config_.lag_s) return false;  // close behind its plan: on it
  // The direction the body tried to move in: towards the first later plan sample that left the
  // stop (a plan from rest has no velocity at its start, where such contacts happen). The plan
  // is farther than `left` from the stop by now, so there is one.
  const double left = std::min(config_.stale_m, 0.5 * offset);
  std::optional<Eigen::Vector3d> direction;
  for (double t = t_stop; t <= t_end + 1e-9 && !direction; t += kSampleS)
    if (const std::optional<motion::FlatState> s = plan.evaluate(t); s && (s->position_m - position_W).norm() > left)
      direction = (s->position_m - position_W).normalized();
  if (!direction) direction = (expected->position_m - position_W).normalized();
  ++contacts_;
  for (Contact& k : known_)
    if ((k.stop_W - position_W).norm() <= config_.stale_m && k.direction_W.dot(*direction) >= kSameWayCos) {
      ++k.hits;
      return true;
    }
  known_.push_back({position_W, *direction, 1});
  return true;
}

std::optional<ContactMap::Contact> ContactMap::at(const Eigen::Vector3d& position_W) const {
  std::optional<Contact> here;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (const Contact& k : known_)
    if ((k.stop_W - position_W).norm() <= config_.stale_m) {
      sum += k.direction_W;
      ++n;
      here = Contact{k.stop_W, Eigen::Vector3d::Zero(), (here ? here->hits : 0) + k.hits};
    }
  if (!here || sum.norm() < kOneWayNorm * n) return std::nullopt;
  here->direction_W = sum.normalized();
  return here;
}

int ContactMap::hitsAt(const Eigen::Vector3d& position_W) const {
  int hits = 0;
  for (const Contact& k : known_)
    if ((k.stop_W - position_W).norm() <= config_.stale_m) hits += k.hits;
  return hits;
}

bool ContactMap::couldHold(const Contact& contact, const Eigen::Vector3d& centre_W, double resolution_m) const {
  // The region: points o with |o - stop| > r (the body stood there, free) and |o - q| <= r for
  // some q = stop + s d, 0 < s <= reach (it would have touched them). Such an o has
  // (o - stop) . d > s / 2 > 0. A cell can hold one only if its centre passes each bound
  // widened by the cell's half diagonal.
  const double r = config_.body_radius_m;
  const double h = 0.5 * std::sqrt(3.0) * resolution_m;
  const Eigen::Vector3d v = centre_W - contact.stop_W;
  const double along = v.dot(contact.direction_W);
  if (along <= -h) return false;                  // wholly behind the stop
  if (v.norm() + h <= r) return false;            // wholly inside the body where it stood
  const double s = std::clamp(along, 0.0, config_.reach_m);
  return (v - s * contact.direction_W).norm() <= r + h;  // within reach of the body going on
}

void ContactMap::apply(GridSnapshot& snapshot) const {
  // Every cell that could hold a point of the region has its centre within r + h of the
  // segment [stop, stop + reach d], so within this ball around the segment's middle.
  const double h = 0.5 * std::sqrt(3.0) * snapshot.resolution_m;
  for (const Contact& contact : known_) {
    const Eigen::Vector3d mid = contact.stop_W + 0.5 * config_.reach_m * contact.direction_W;
    snapshot.forEachCellIndexInBall(mid, 0.5 * config_.reach_m + config_.body_radius_m + h,
                                    [&](const Eigen::Vector3i& ijk, float& p) {
                                      if (couldHold(contact, snapshot.cellCenter_W(ijk), snapshot.resolution_m)) p = 1.0F;
                                    });
  }
}

}  // namespace murmur::planning
