// EM on depth frames of the synthetic room (tests/robot_agent/mapping/frame/synthetic_depth_scene.h):
// the fast GmmFitter against the dense textbook EM (same data, same initialisation, same
// iterations) and OpenCV's cv::ml::EM. Counters: ll = exact mean log-likelihood per point of the
// returned mixture (nats), iters = EM iterations, cand = components evaluated per point.

#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "robot_agent/mapping/em/gmm_fitter.h"
#include "robot_agent/mapping/em/mixture_likelihood.h"
#include "robot_agent/mapping/frame/depth_to_points.h"
#include "tests/robot_agent/mapping/em/dense_em_oracle.h"
#include "tests/robot_agent/mapping/frame/synthetic_depth_scene.h"

namespace {

using murmur::mapping::GaussianComponent;
using murmur::mapping::GmmFitter;
using murmur::mapping::PointCloud;

const PointCloud& frameCloud(int width) {
  static std::map<int, PointCloud> clouds;
  auto it = clouds.find(width);
  if (it == clouds.end()) {
    const auto frame = murmur::mapping::testing::warehouseTestFrame(width, width * 3 / 4);
    PointCloud cloud;
    murmur::mapping::DepthToPoints().convert(frame.view(), cloud);
    it = clouds.emplace(width, std::move(cloud)).first;
  }
  return it->second;
}

// Iterations the fast fitter takes on this frame: the baselines run the same number.
int fastIterations(int width) {
  static std::map<int, int> iterations;
  if (!iterations.count(width)) {
    const PointCloud& cloud = frameCloud(width);
    GmmFitter fitter;
    std::vector<GaussianComponent> out;
    iterations[width] = fitter.fitPoints(cloud.points_W, cloud.pixels, cloud.origin_W, true, out).iterations;
  }
  return iterations[width];
}

void BM_FastEm(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const PointCloud& cloud = frameCloud(width);
  GmmFitter::Config config;
  config.initialisation = state.range(1) == 0 ? murmur::mapping::EmInitialisation::kSpatialMedian
                                              : murmur::mapping::EmInitialisation::kPixelTiles;
  config.max_thickness_m = 0.01 * static_cast<double>(state.range(2));  // 0: the bound off
  GmmFitter fitter(config);
  std::vector<GaussianComponent> out;
  GmmFitter::Stats stats;
  for (auto _ : state) {
    out.clear();
    stats = fitter.fitPoints(cloud.points_W, cloud.pixels, cloud.origin_W, true, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["points"] = static_cast<double>(stats.points);
  state.counters["J"] = stats.initial_components;
  state.counters["iters"] = stats.iterations;
  state.counters["cand"] = stats.mean_candidates;
  state.counters["ll"] = murmur::mapping::meanLogLikelihood(cloud.points_W, out);
}
BENCHMARK(BM_FastEm)
    ->ArgNames({"width", "pixel_tiles", "thick_cm"})
    ->Args({160, 0, 10})
    ->Args({320, 0, 10})
    ->Args({160, 1, 10})
    ->Args({320, 1, 10})
    ->Args({160, 0, 0})
    ->Args({320, 0, 0})
    ->Unit(benchmark::kMillisecond);

void BM_DenseTextbookEm(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const PointCloud& cloud = frameCloud(width);
  GmmFitter fitter;
  const std::vector<GaussianComponent> initial = fitter.initialMixture(cloud.points_W, cloud.pixels);
  const int iterations = fastIterations(width);
  murmur::mapping::testing::DenseEmResult result;
  for (auto _ : state) {
    result = murmur::mapping::testing::denseEm(cloud.points_W, initial, iterations, fitter.config().covariance_floor_m2);
    benchmark::DoNotOptimize(result.components.data());
  }
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["J"] = static_cast<double>(initial.size());
  state.counters["iters"] = iterations;
  state.counters["ll"] = murmur::mapping::meanLogLikelihood(cloud.points_W, result.components);
}
BENCHMARK(BM_DenseTextbookEm)->ArgName("width")->Arg(160)->Unit(benchmark::kMillisecond);

// Dense EM as one would first write it efficiently in plain C++: every point against every
// component with precomputed precisions, log-sum-exp, sufficient statistics relative to the
// current means (no N x J matrix), the same eigenvalue floor; no neighbourhoods, no SIMD.
std::vector<GaussianComponent> plainDenseEm(const std::vector<Eigen::Vector3f>& points,
                                            const std::vector<GaussianComponent>& initial, int iterations,
                                            double floor_m2) {
  std::vector<GaussianComponent> mix = initial;
  const std::size_t J = mix.size();
  std::vector<Eigen::Vector3d> mean(J);
  std::vector<Eigen::Matrix3d> precision(J);
  std::vector<double> log_norm(J);
  std::vector<double> lp(J);
  std::vector<double> r_sum(J);
  std::vector<Eigen::Vector3d> s1(J);
  std::vector<Eigen::Matrix3d> s2(J);
  for (int it = 0; it < iterations; ++it) {
    double total = 0.0;
    for (const GaussianComponent& c : mix) total += c.support;
    for (std::size_t j = 0; j < J; ++j) {
      mean[j] = mix[j].mean_W.cast<double>();
      const Eigen::Matrix3d cov = mix[j].covariance.cast<double>();
      precision[j] = cov.inverse();
      log_norm[j] = std::log(mix[j].support / total) - 0.5 * std::log(cov.determinant()) - 1.5 * std::log(2 * M_PI);
      r_sum[j] = 0.0;
      s1[j].setZero();
      s2[j].setZero();
    }
    for (const Eigen::Vector3f& p : points) {
      const Eigen::Vector3d x = p.cast<double>();
      double best = -INFINITY;
      for (std::size_t j = 0; j < J; ++j) {
        const Eigen::Vector3d d = x - mean[j];
        lp[j] = log_norm[j] - 0.5 * d.dot(precision[j] * d);
        best = std::max(best, lp[j]);
      }
      double sum = 0.0;
      for (double& v : lp) sum += (v = std::exp(v - best));
      for (std::size_t j = 0; j < J; ++j) {
        const double r = lp[j] / sum;
        const Eigen::Vector3d d = x - mean[j];
        r_sum[j] += r;
        s1[j] += r * d;
        s2[j].noalias() += r * d * d.transpose();
      }
    }
    for (std::size_t j = 0; j < J; ++j) {
      if (r_sum[j] <= 0.0) continue;
      const Eigen::Vector3d shift = s1[j] / r_sum[j];
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s2[j] / r_sum[j] - shift * shift.transpose());
      const Eigen::Vector3d lambda = es.eigenvalues().cwiseMax(floor_m2);
      mix[j].mean_W = (mean[j] + shift).cast<float>();
      mix[j].covariance = (es.eigenvectors() * lambda.asDiagonal() * es.eigenvectors().transpose()).cast<float>();
      mix[j].support = static_cast<float>(r_sum[j]);
    }
  }
  return mix;
}

void BM_DensePlainEm(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const PointCloud& cloud = frameCloud(width);
  GmmFitter fitter;
  const std::vector<GaussianComponent> initial = fitter.initialMixture(cloud.points_W, cloud.pixels);
  const int iterations = fastIterations(width);
  std::vector<GaussianComponent> result;
  for (auto _ : state) {
    result = plainDenseEm(cloud.points_W, initial, iterations, fitter.config().covariance_floor_m2);
    benchmark::DoNotOptimize(result.data());
  }
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["J"] = static_cast<double>(initial.size());
  state.counters["iters"] = iterations;
  state.counters["ll"] = murmur::mapping::meanLogLikelihood(cloud.points_W, result);
}
BENCHMARK(BM_DensePlainEm)->ArgName("width")->Arg(160)->Unit(benchmark::kMillisecond);

// cv::ml::EM from the same initial mixture (trainE), generic covariances. Far too slow for the
// full iteration count, so it runs with maxIters = range(1) = 2, which in OpenCV 4.6 is two
// E-steps and one M-step; its time per E-step is the figure.
void BM_OpenCvEm(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int iterations = static_cast<int>(state.range(1));
  const PointCloud& cloud = frameCloud(width);
  GmmFitter fitter;
  const std::vector<GaussianComponent> initial = fitter.initialMixture(cloud.points_W, cloud.pixels);
  const int J = static_cast<int>(initial.size());
  cv::Mat samples(static_cast<int>(cloud.size()), 3, CV_64F);
  for (int i = 0; i < samples.rows; ++i)
    for (int d = 0; d < 3; ++d) samples.at<double>(i, d) = cloud.points_W[static_cast<std::size_t>(i)][d];
  cv::Mat means0(J, 3, CV_64F);
  cv::Mat weights0(1, J, CV_64F);
  std::vector<cv::Mat> covs0;
  double total = 0;
  for (const GaussianComponent& c : initial) total += c.support;
  for (int j = 0; j < J; ++j) {
    const GaussianComponent& c = initial[static_cast<std::size_t>(j)];
    cv::Mat cov(3, 3, CV_64F);
    for (int d = 0; d < 3; ++d) {
      means0.at<double>(j, d) = c.mean_W[d];
      for (int e = 0; e < 3; ++e) cov.at<double>(d, e) = c.covariance(d, e);
    }
    weights0.at<double>(0, j) = c.support / total;
    covs0.push_back(cov);
  }
  cv::Ptr<cv::ml::EM> em;
  for (auto _ : state) {
    em = cv::ml::EM::create();
    em->setClustersNumber(J);
    em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_GENERIC);
    em->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT, iterations, 0.0));
    em->trainE(samples, means0, covs0, weights0);
  }
  std::vector<GaussianComponent> fitted(initial);
  std::vector<cv::Mat> covs;
  em->getCovs(covs);
  const cv::Mat means = em->getMeans();
  const cv::Mat weights = em->getWeights();
  for (int j = 0; j < J; ++j) {
    GaussianComponent& c = fitted[static_cast<std::size_t>(j)];
    for (int d = 0; d < 3; ++d) {
      c.mean_W[d] = static_cast<float>(means.at<double>(j, d));
      for (int e = 0; e < 3; ++e) c.covariance(d, e) = static_cast<float>(covs[static_cast<std::size_t>(j)].at<double>(d, e));
    }
    c.support = static_cast<float>(weights.at<double>(0, j) * static_cast<double>(cloud.size()));
  }
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["J"] = J;
  state.counters["iters"] = iterations;
  state.counters["ll"] = murmur::mapping::meanLogLikelihood(cloud.points_W, fitted);
}
// The fast fitter under OpenCV's settings for a like-for-like log-likelihood: one M-step from
// the same initialisation, and practically no covariance floor (OpenCV floors at DBL_EPSILON).
void BM_FastEmOpenCvSettings(benchmark::State& state) {
  const PointCloud& cloud = frameCloud(static_cast<int>(state.range(0)));
  GmmFitter::Config config;
  config.max_iterations = 1;
  config.covariance_floor_m2 = 1e-12;
  GmmFitter fitter(config);
  std::vector<GaussianComponent> out;
  GmmFitter::Stats stats;
  for (auto _ : state) {
    out.clear();
    stats = fitter.fitPoints(cloud.points_W, cloud.pixels, cloud.origin_W, true, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["points"] = static_cast<double>(stats.points);
  state.counters["J"] = stats.initial_components;
  state.counters["iters"] = stats.iterations;
  state.counters["ll"] = murmur::mapping::meanLogLikelihood(cloud.points_W, out);
}
BENCHMARK(BM_FastEmOpenCvSettings)->ArgName("width")->Arg(160)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_OpenCvEm)->ArgNames({"width", "iters"})->Args({160, 2})->Iterations(1)->Repetitions(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
