#include "monitor/team/team_map_view.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace murmur::monitor {

bool TeamMapView::addComponent(const MapEllipse& c) {
  if (config_.in_range_only && !c.in_range) return false;
  if (ellipses_.size() >= config_.max_components) return false;
  if (!c.mean_W.allFinite() || !c.cov_W.allFinite()) return false;
  if (!seen_.insert(c.id).second) return false;
  // The x-y marginal of the Gaussian: its covariance is the top-left 2x2 block.
  const Eigen::Matrix2d cov_xy = c.cov_W.topLeftCorner<2, 2>();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov_xy);
  const Eigen::Vector2d lambda = eig.eigenvalues().cwiseMax(0.0);  // ascending
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  ellipses_.push_back({static_cast<double>(c.robot), c.mean_W.x(), c.mean_W.y(), config_.sigma_scale * std::sqrt(lambda(1)),
                       config_.sigma_scale * std::sqrt(lambda(0)), std::atan2(major.y(), major.x())});
  return true;
}

void TeamMapView::upsertView(const ViewMarker& view) { views_[view.id] = view; }

void TeamMapView::removeView(std::uint64_t id) { views_.erase(id); }

nlohmann::json TeamMapView::ellipsesJson(std::size_t since, std::size_t max_count) const {
  const std::size_t begin = std::min(since, ellipses_.size());
  const std::size_t end = begin + std::min(max_count, ellipses_.size() - begin);
  nlohmann::json list = nlohmann::json::array();
  auto round = [](double v) { return std::round(v * 1000.0) / 1000.0; };  // mm is plenty on a map
  for (std::size_t i = begin; i < end; ++i) {
    const auto& e = ellipses_[i];
    list.push_back({static_cast<int>(e[0]), round(e[1]), round(e[2]), round(e[3]), round(e[4]), round(e[5])});
  }
  return {{"next", end}, {"total", ellipses_.size()}, {"ellipses", list}};
}

nlohmann::json TeamMapView::viewsJson() const {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& [id, v] : views_) list.push_back({v.robot, v.p_W.x(), v.p_W.y(), v.yaw_rad, v.gain_bits});
  return list;
}

}  // namespace murmur::monitor
