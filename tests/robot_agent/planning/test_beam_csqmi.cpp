#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "robot_agent/planning/beam_csqmi.h"

namespace murmur::planning {
namespace {

constexpr double kBruteForceTol = 1e-9;  // closed form vs enumeration + quadrature, nats
constexpr double kTruncationTol = 1e-3;  // default kernel cutoff (4 sqrt(2) sigma) vs untruncated, relative
constexpr double kTableTol = 1e-4;     // tabulated kernel vs std::exp at the same cutoff, relative
constexpr double kSigma = 0.05;

// Brute force: enumerate all 2^n maps m with p(m) = prod p(m_i); the reading given m is
// N(z; mu_first_occupied(m), sigma^2) (max range if none). Integrate over z on a fine grid:
//   I_CS = log sum_m int p(m,z)^2 + log sum_m p(m)^2 int p(z)^2 - 2 log sum_m p(m) int p(m,z) p(z).
double bruteForceCsqmi(const std::vector<double>& mu, const std::vector<double>& o, double max_range, double sigma) {
  const std::size_t n = mu.size();
  const std::size_t maps = std::size_t{1} << n;
  std::vector<double> pm(maps), mean(maps);
  for (std::size_t m = 0; m < maps; ++m) {
    double p = 1.0;
    double first = max_range;
    bool found = false;
    for (std::size_t i = 0; i < n; ++i) {
      const bool occ = (m >> i) & 1U;
      p *= occ ? o[i] : 1.0 - o[i];
      if (occ && !found) {
        first = mu[i];
        found = true;
      }
    }
    pm[m] = p;
    mean[m] = first;
  }
  // Trapezoid rule on a Gaussian integrand with dz << sigma is exponentially accurate.
  const double z_lo = mu.front() - 12.0 * sigma, z_hi = max_range + 12.0 * sigma;
  const double dz = sigma / 40.0;
  const int steps = static_cast<int>(std::ceil((z_hi - z_lo) / dz));
  const double norm = 1.0 / (std::sqrt(2.0 * M_PI) * sigma);
  double joint2 = 0.0, pz2 = 0.0, cross = 0.0, sum_pm2 = 0.0;
  for (std::size_t m = 0; m < maps; ++m) sum_pm2 += pm[m] * pm[m];
  std::vector<double> pmz(maps);
  for (int s = 0; s <= steps; ++s) {
    const double z = z_lo + s * dz;
    const double weight = (s == 0 || s == steps) ? 0.5 * dz : dz;
    double pz = 0.0;
    for (std::size_t m = 0; m < maps; ++m) {
      const double e = (z - mean[m]) / sigma;
      pmz[m] = pm[m] * norm * std::exp(-0.5 * e * e);
      pz += pmz[m];
    }
    double j2 = 0.0, cr = 0.0;
    for (std::size_t m = 0; m < maps; ++m) {
      j2 += pmz[m] * pmz[m];
      cr += pm[m] * pmz[m] * pz;
    }
    joint2 += weight * j2;
    pz2 += weight * pz * pz;
    cross += weight * cr;
  }
  return std::log(joint2) + std::log(sum_pm2 * pz2) - 2.0 * std::log(cross);
}

BeamCsqmi untruncated() {
  BeamCsqmi::Config c;
  c.range_noise_sigma_m = kSigma;
  c.kernel_cutoff_sigmas = 1e6;
  return BeamCsqmi(c);
}

TEST(BeamCsqmi, MatchesBruteForceEnumerationUpToEightCells) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BeamCsqmi csqmi = untruncated();
  for (std::size_t n = 1; n <= 8; ++n) {
    for (int trial = 0; trial < 3; ++trial) {
      std::vector<double> mu, o;
      double r = 0.3;
      for (std::size_t i = 0; i < n; ++i) {
        r += trial == 0 ? 0.1 : 0.02 + 0.12 * u(rng);  // regular and irregular spacing
        mu.push_back(r);
        const double v = u(rng);
        o.push_back(trial == 2 && i % 3 == 0 ? 0.5 : (v < 0.15 ? 1.0 : v));
      }
      const double max_range = r + 0.15;
      const double expected = bruteForceCsqmi(mu, o, max_range, kSigma);
      EXPECT_NEAR(csqmi.evaluate(mu, o, max_range), expected, kBruteForceTol) << "n " << n << " trial " << trial;
    }
  }
}

TEST(BeamCsqmi, DefaultTruncationIsCloseToTheFullKernel) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BeamCsqmi full = untruncated();
  BeamCsqmi::Config c;
  c.range_noise_sigma_m = kSigma;
  BeamCsqmi truncated(c);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> mu, o;
    for (int i = 0; i < 50; ++i) {
      mu.push_back(0.1 * (i + 1));
      o.push_back(u(rng) < 0.7 ? 0.1 : 0.5 + 0.4 * u(rng));
    }
    const double exact = full.evaluate(mu, o, 5.5);
    EXPECT_NEAR(truncated.evaluate(mu, o, 5.5), exact, kTruncationTol * exact);
  }
}

TEST(BeamCsqmi, TabulatedKernelMatchesStdExpAtTheSameCutoff) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BeamCsqmi::Config c;
  c.range_noise_sigma_m = kSigma;
  c.tabulated_kernel = false;
  BeamCsqmi exact(c);
  c.tabulated_kernel = true;
  BeamCsqmi tabulated(c);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> mu, o;
    double r = 0.2;
    for (int i = 0; i < 50; ++i) {
      r += 0.01 + 0.12 * u(rng);  // irregular spacing: every part of the table is read
      mu.push_back(r);
      o.push_back(u(rng) < 0.6 ? 0.1 : 0.2 + 0.75 * u(rng));
    }
    const double reference = exact.evaluate(mu, o, r + 0.2);
    EXPECT_NEAR(tabulated.evaluate(mu, o, r + 0.2), reference, kTableTol * reference) << "trial " << trial;
  }
}

TEST(BeamCsqmi, ZeroWhenEveryCellIsKnown) {
  std::mt19937 rng(9);
  BeamCsqmi csqmi = untruncated();
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> mu, o;
    for (int i = 0; i < 30; ++i) {
      mu.push_back(0.1 * (i + 1));
      o.push_back((rng() % 4U) == 0 ? 1.0 : 0.0);
    }
    EXPECT_NEAR(csqmi.evaluate(mu, o, 3.5), 0.0, 1e-12);
  }
  EXPECT_NEAR(csqmi.evaluate(std::vector<double>{}, std::vector<double>{}, 5.0), 0.0, 1e-12);
}

TEST(BeamCsqmi, PositiveAndGrowingWithUnknownCellsInRange) {
  BeamCsqmi csqmi = untruncated();
  double previous = 0.0;
  for (int unknown = 1; unknown <= 8; ++unknown) {
    // Known-free cells with `unknown` unknown cells spread along the beam.
    std::vector<double> mu, o;
    for (int i = 0; i < 40; ++i) {
      mu.push_back(0.1 * (i + 1));
      o.push_back(i % 5 == 4 && i / 5 < unknown ? 0.5 : 0.0);
    }
    const double info = csqmi.evaluate(mu, o, 4.5);
    EXPECT_GT(info, previous) << unknown << " unknown cells";
    previous = info;
  }
}

}  // namespace
}  // namespace murmur::planning
