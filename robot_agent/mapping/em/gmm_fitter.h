#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "robot_agent/mapping/em/candidate_grid.h"
#include "robot_agent/mapping/em/median_split_initialiser.h"
#include "robot_agent/mapping/frame/point_cloud.h"
#include "robot_agent/mapping/gaussian_component.h"

namespace murmur::mapping {

/// Where the initial components of EM come from (docs/mapping_em.md).
enum class EmInitialisation {
  kPixelTiles,     ///< median split of the image into tiles of about R_c pixels (falls back to 3D without pixels)
  kSpatialMedian,  ///< median split of the points in 3D
};

/// YAML spellings of EmInitialisation.
constexpr std::array<std::pair<EmInitialisation, const char*>, 2> enumNames(EmInitialisation) {
  return {{{EmInitialisation::kPixelTiles, "pixel_tiles"}, {EmInitialisation::kSpatialMedian, "spatial_median"}}};
}

/// Fast expectation-maximisation of a full-covariance 3D Gaussian mixture (Sec. IV-A), fast by
/// structure: median-split initialisation (3D or image tiles), per-cell candidate components
/// (k-sigma ellipsoids in a uniform grid: the responsibility truncation, with its bound), a SIMD
/// E-step, closed-form 3x3 algebra, no per-point allocation. docs/mapping_em.md.
/// Reuses internal buffers between calls: one instance per thread.
class GmmFitter {
 public:
  /// Parameters; the defaults are the paper's R_c and values measured in docs/mapping_em.md.
  struct Config {
    int points_per_component = 160;           ///< R_c: J = max(1, |Z| / R_c) (Sec. IV-A)
    int max_iterations = 30;                  ///< EM iterations at most
    double log_likelihood_tolerance = 1e-3;   ///< stop when the mean log-likelihood gains less, nats/point
    double covariance_floor_m2 = 1e-4;        ///< smallest covariance eigenvalue, m^2 (1 cm std)
    double neighbourhood_sigma = 4.0;         ///< truncation: responsibility 0 beyond k Mahalanobis units
    double min_support_points = 1.0;          ///< components modelling fewer points are dropped
    EmInitialisation initialisation = EmInitialisation::kSpatialMedian;  ///< measured better (docs)
    /// Returns only: an initial group whose thinnest standard deviation exceeds this is cut
    /// in two along that axis until thin (0: no bound; docs/mapping_em.md, 2.1, "Thickness").
    double max_thickness_m = 0.1;
    int thickness_min_half_points = 8;  ///< ... unless a half would have fewer points

    template <class V>
    void visitFields(V& v) {
      v("points_per_component", points_per_component);
      v("max_iterations", max_iterations);
      v("log_likelihood_tolerance", log_likelihood_tolerance);
      v("covariance_floor_m2", covariance_floor_m2);
      v("neighbourhood_sigma", neighbourhood_sigma);
      v("min_support_points", min_support_points);
      v("initialisation", initialisation);
      v("max_thickness_m", max_thickness_m);
      v("thickness_min_half_points", thickness_min_half_points);
    }
    void validate(murmur::config::Issues& issues) const {
      issues.check(points_per_component >= 1, "points_per_component", "must be >= 1");
      issues.check(max_iterations >= 0, "max_iterations", "must be >= 0");
      issues.check(log_likelihood_tolerance >= 0.0, "log_likelihood_tolerance", "must be >= 0");
      issues.check(covariance_floor_m2 > 0.0, "covariance_floor_m2", "must be > 0");
      issues.check(neighbourhood_sigma >= 2.0, "neighbourhood_sigma", "must be >= 2");
      issues.check(min_support_points >= 0.0, "min_support_points", "must be >= 0");
      issues.check(max_thickness_m >= 0.0, "max_thickness_m", "must be >= 0 (0: no bound)");
      issues.check(thickness_min_half_points >= 1, "thickness_min_half_points", "must be >= 1");
    }
  };

  /// What one fit did.
  struct Stats {
    std::size_t points = 0;              ///< finite points fitted
    std::size_t skipped_non_finite = 0;  ///< points dropped as NaN, infinite or beyond 1e6 m
    int initial_components = 0;          ///< J
    int components = 0;                  ///< components returned
    int iterations = 0;                  ///< EM iterations run (E-step + M-step)
    bool converged = false;              ///< stopped on the log-likelihood tolerance
    double mean_log_likelihood = 0.0;    ///< nats/point at the last E-step (truncated mixture; a lower bound)
    double mean_candidates = 0.0;        ///< components evaluated per point, mean over iterations
  };
  /// Stats of the two fits of one frame.
  struct FrameStats {
    Stats in_range;      ///< returns
    Stats out_of_range;  ///< no-return beams
  };

  /// Default config.
  GmmFitter() = default;
  /// Takes a validated config.
  explicit GmmFitter(const Config& config) : config_(config) {}

  /// Fits the in-range and the no-return points of cloud separately, appending the components
  /// (id zero, origin = cloud.origin_W, in_range flagged) to components.
  FrameStats fit(const PointCloud& cloud, std::vector<GaussianComponent>& components);
  /// Fits one point set (pixels: empty or one per point), appending its components.
  Stats fitPoints(std::span<const Eigen::Vector3f> points_W, std::span<const PixelIndex> pixels,
                  const Eigen::Vector3f& origin_W, bool in_range, std::vector<GaussianComponent>& components);
  /// The initial mixture fitPoints starts from (same filtering, J and thickness bound), for
  /// oracles and tests.
  std::vector<GaussianComponent> initialMixture(std::span<const Eigen::Vector3f> points_W,
                                                std::span<const PixelIndex> pixels, bool in_range = true);

  /// The config in use.
  const Config& config() const { return config_; }

 private:
  struct Model {  // one component in the form the E-step wants (float, upper-triangle precision)
    Eigen::Vector3f mean;
    float p00, p01, p02, p11, p12, p22;
    float log_norm;  // log pi - 0.5 log|Sigma| - 1.5 log(2 pi)
  };
  struct Accumulator {  // sufficient statistics relative to the component's current mean
    double r = 0.0;
    Eigen::Vector3d s1 = Eigen::Vector3d::Zero();
    std::array<double, 6> s2{};
  };

  std::size_t gather(std::span<const Eigen::Vector3f> points_W, std::span<const PixelIndex> pixels,
                     const std::uint8_t* flags, std::uint8_t wanted);
  Stats fitGathered(const Eigen::Vector3f& origin_W, bool in_range, std::vector<GaussianComponent>& components);
  void initialiseGathered(bool in_range, std::vector<GaussianComponent>& initial);
  void setModel(std::size_t j, const Eigen::Vector3d& mean, const Eigen::Matrix3d& covariance, double weight);
  double expectation(double& evaluated_per_point);
  void maximisation();

  Config config_;
  MedianSplitInitialiser initialiser_;
  CandidateGrid grid_;
  std::vector<Eigen::Vector3f> points_;  // gathered finite points of the current fit
  std::vector<Eigen::Vector3f> sorted_;  // the same, in grid-cell order
  std::vector<PixelIndex> pixels_;
  std::vector<GaussianComponent> work_;  // current mixture (mean, covariance, support)
  std::vector<Model> models_;
  std::vector<std::uint8_t> alive_;
  std::vector<AxisBox> boxes_;           // k-sigma ellipsoids, refreshed by setModel
  std::vector<Accumulator> acc_;
  std::vector<std::uint32_t> all_alive_;
  std::vector<float> scratch_;
  Eigen::Array<float, Eigen::Dynamic, 10> soa_;       // E-step candidates of one cell (detail::CellTable)
  Eigen::Array<float, Eigen::Dynamic, 10> cell_acc_;  // E-step sums of one cell, same layout
  Eigen::ArrayXf lp_;                           // per-candidate log-density, then responsibility
};

}  // namespace murmur::mapping
