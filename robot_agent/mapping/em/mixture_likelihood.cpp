#include "robot_agent/mapping/em/mixture_likelihood.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "robot_agent/mapping/em/gaussian_math.h"

namespace murmur::mapping {

double meanLogLikelihood(std::span<const Eigen::Vector3f> points_W, std::span<const GaussianComponent> components) {
  double total_support = 0.0;
  for (const GaussianComponent& c : components) total_support += std::max(0.0F, c.support);
  if (components.empty() || !(total_support > 0.0)) return -std::numeric_limits<double>::infinity();
  struct Term {
    Eigen::Vector3d mean;
    Eigen::Matrix3d precision;
    double log_norm;
  };
  std::vector<Term> terms;
  for (const GaussianComponent& c : components) {
    if (!(c.support > 0.0F)) continue;
    const Eigen::Matrix3d cov = c.covariance.cast<double>();
    const Eigen::LLT<Eigen::Matrix3d> llt(cov);
    const Eigen::Matrix3d l = llt.matrixL();
    const double log_det = 2.0 * l.diagonal().array().log().sum();
    terms.push_back({c.mean_W.cast<double>(), llt.solve(Eigen::Matrix3d::Identity()),
                     std::log(c.support / total_support) - 0.5 * log_det - kLog2Pi3Half});
  }
  std::vector<double> lp(terms.size());
  double sum_ll = 0.0;
  std::size_t used = 0;
  for (const Eigen::Vector3f& p : points_W) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d x = p.cast<double>();
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < terms.size(); ++j) {
      const Eigen::Vector3d d = x - terms[j].mean;
      lp[j] = terms[j].log_norm - 0.5 * d.dot(terms[j].precision * d);
      best = std::max(best, lp[j]);
    }
    double s = 0.0;
    for (const double v : lp) s += std::exp(v - best);
    sum_ll += best + std::log(s);
    ++used;
  }
  return used == 0 ? -std::numeric_limits<double>::infinity() : sum_ll / static_cast<double>(used);
}

}  // namespace murmur::mapping
