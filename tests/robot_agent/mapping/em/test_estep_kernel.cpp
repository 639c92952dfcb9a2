#include "robot_agent/mapping/em/estep_kernel.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace murmur::mapping::detail {
namespace {

constexpr double kLogLikelihoodTol = 1e-4;  // nats per point: float kernels, different exp/FMA
constexpr double kSumRelTol = 1e-4;         // responsibility sums, relative to their scale

struct Case {
  std::vector<float> table;
  std::vector<float> xyz;
  std::ptrdiff_t stride = 0;
  std::ptrdiff_t candidates = 0;
};

Case randomCase(int candidates, int points, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-1.0F, 1.0F);
  std::uniform_real_distribution<float> prec(20.0F, 400.0F);
  Case c;
  c.candidates = candidates;
  c.stride = (candidates + 7) / 8 * 8;
  c.table.assign(static_cast<std::size_t>(10 * c.stride), 0.0F);
  for (std::ptrdiff_t k = 0; k < c.stride; ++k) {
    const bool real = k < candidates;
    auto at = [&](int f) -> float& { return c.table[static_cast<std::size_t>(f * c.stride + k)]; };
    for (int f = 0; f < 3; ++f) at(f) = real ? pos(rng) : 0.0F;
    for (int f = 3; f < 6; ++f) at(f) = real ? prec(rng) : 0.0F;
    for (int f = 6; f < 9; ++f) at(f) = real ? 0.1F * pos(rng) * at(3) : 0.0F;  // keeps it positive-definite
    at(9) = real ? -2.0F + pos(rng) : -INFINITY;
  }
  for (int i = 0; i < 3 * points; ++i) c.xyz.push_back(pos(rng));
  return c;
}

// Plain scalar reference of the kernel contract (double precision, std::exp).
double reference(const Case& c, std::vector<double>& sums) {
  sums.assign(static_cast<std::size_t>(10 * c.stride), 0.0);
  double ll = 0.0;
  const auto T = [&](int f, std::ptrdiff_t k) { return static_cast<double>(c.table[static_cast<std::size_t>(f * c.stride + k)]); };
  for (std::size_t i = 0; i < c.xyz.size() / 3; ++i) {
    std::vector<double> lp(static_cast<std::size_t>(c.candidates));
    double best = -INFINITY;
    for (std::ptrdiff_t k = 0; k < c.candidates; ++k) {
      const double dx = c.xyz[3 * i] - T(0, k), dy = c.xyz[3 * i + 1] - T(1, k), dz = c.xyz[3 * i + 2] - T(2, k);
      const double q = T(3, k) * dx * dx + T(4, k) * dy * dy + T(5, k) * dz * dz + T(6, k) * dx * dy +
                       T(7, k) * dx * dz + T(8, k) * dy * dz;
      lp[static_cast<std::size_t>(k)] = T(9, k) - 0.5 * q;
      best = std::max(best, lp[static_cast<std::size_t>(k)]);
    }
    double total = 0.0;
    for (double& v : lp) total += (v = std::exp(std::max(v - best, -80.0)));
    ll += best + std::log(total);
    for (std::ptrdiff_t k = 0; k < c.candidates; ++k) {
      const double r = lp[static_cast<std::size_t>(k)] / total;
      const double d[3] = {c.xyz[3 * i] - T(0, k), c.xyz[3 * i + 1] - T(1, k), c.xyz[3 * i + 2] - T(2, k)};
      const double v[10] = {r, r * d[0], r * d[1], r * d[2], r * d[0] * d[0], r * d[0] * d[1],
                            r * d[0] * d[2], r * d[1] * d[1], r * d[1] * d[2], r * d[2] * d[2]};
      for (int s = 0; s < 10; ++s) sums[static_cast<std::size_t>(s * c.stride + k)] += v[s];
    }
  }
  return ll;
}

void expectMatchesReference(EStepCellFn kernel) {
  for (const int candidates : {1, 3, 8, 13, 17, 30}) {
    SCOPED_TRACE(candidates);
    const Case c = randomCase(candidates, 300, 11U + static_cast<unsigned>(candidates));
    std::vector<double> ref_sums;
    const double ref_ll = reference(c, ref_sums);
    std::vector<float> scratch(static_cast<std::size_t>(4 * (c.stride + 8)));
    std::vector<float> sums(static_cast<std::size_t>(10 * c.stride), 0.0F);
    const CellTable table{c.table.data(), c.stride, c.candidates};
    const double ll = kernel(table, c.xyz.data(), c.xyz.size() / 3, scratch.data(), sums.data());
    EXPECT_NEAR(ll / 300.0, ref_ll / 300.0, kLogLikelihoodTol);
    for (int s = 0; s < 10; ++s) {
      double scale = 1e-6;
      for (std::ptrdiff_t k = 0; k < c.candidates; ++k) scale = std::max(scale, std::abs(ref_sums[static_cast<std::size_t>(s * c.stride + k)]));
      for (std::ptrdiff_t k = 0; k < c.stride; ++k) {
        EXPECT_NEAR(sums[static_cast<std::size_t>(s * c.stride + k)], ref_sums[static_cast<std::size_t>(s * c.stride + k)],
                    kSumRelTol * scale);
      }
    }
  }
}

TEST(EStepKernel, BaselineMatchesScalarReference) { expectMatchesReference(&eStepCellBaseline); }

TEST(EStepKernel, Avx2MatchesScalarReference) {
  if (eStepCellAvx2() == nullptr || eStepCellBest() != eStepCellAvx2()) GTEST_SKIP() << "no AVX2+FMA here";
  EXPECT_TRUE(__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"));
  expectMatchesReference(eStepCellAvx2());
}

}  // namespace
}  // namespace murmur::mapping::detail
