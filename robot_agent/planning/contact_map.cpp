#include "robot_agent/planning/contact_map.h"

#include <cmath>
#include <limits>
#include <optional>

namespace murmur::planning {
namespace {
constexpr double kSampleS = 0.02;  // resolution of the search for the stop along the plan
}  // namespace

void ContactMap::Config::validate(config::Issues& issues) const {
  issues.check(offset_m >= 0.0, "offset_m", "must be >= 0");
  issues.check(radius_m >= 0.0, "radius_m", "must be >= 0 (0: off)");
  issues.check(stale_m > 0.0, "stale_m", "must be > 0");
  issues.check(search_back_s > 0.0, "search_back_s", "must be > 0");
}

ContactMap::ContactMap(Config config) : config_(config) {}

bool ContactMap::observe(const motion::PolyTrajectory& plan, const Eigen::Vector3d& position_W, double now_s) {
  if (config_.radius_m <= 0.0) return false;
  const std::optional<motion::FlatState> expected = plan.evaluate(std::min(now_s, plan.endTime()));
  if (!expected || (expected->position_m - position_W).norm() <= config_.stale_m) return false;
  // Where along the plan the robot stopped: the plan's sample nearest to it.
  double best = std::numeric_limits<double>::infinity();
  std::optional<motion::FlatState> stop;
  double t_stop = 0.0;
  const double t_end = std::min(now_s, plan.endTime());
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
  // The direction the body tried to move in: towards the first later plan sample that left the
  // stop (a plan from rest has no velocity at its start, where such contacts happen).
  std::optional<Eigen::Vector3d> direction;
  for (double t = t_stop; t <= t_end + 1e-9 && !direction; t += kSampleS)
    if (const std::optional<motion::FlatState> s = plan.evaluate(t); s && (s->position_m - position_W).norm() > config_.stale_m)
      direction = (s->position_m - position_W).normalized();
  if (!direction) return false;
  const Eigen::Vector3d centre = position_W + *direction * config_.offset_m;
  ++contacts_;
  for (const Eigen::Vector3d& known : centres_W_)
    if ((known - centre).norm() < config_.radius_m) return true;
  centres_W_.push_back(centre);
  return true;
}

void ContactMap::apply(GridSnapshot& snapshot) const {
  for (const Eigen::Vector3d& centre : centres_W_)
    snapshot.forEachCellInBall(centre, config_.radius_m, [](float& p) { p = 1.0F; });
}

}  // namespace murmur::planning
