#pragma once

// Internal to murmur::mapping_em: the per-cell E-step kernel of GmmFitter, built twice (SSE2
// baseline and AVX2+FMA) from estep_kernel.inc and chosen at run time by the CPU's features.

#include <cstddef>

namespace murmur::mapping::detail {

/// One cell's candidates in structure-of-arrays form: column f of `table` (stride floats apart)
/// holds field f (mean x, y, z; precision p00, p11, p22, 2 p01, 2 p02, 2 p12; log-norm) for rows
/// 0..padded-1, padded a multiple of 8, padding rows with log-norm -inf.
struct CellTable {
  const float* table = nullptr;
  std::ptrdiff_t stride = 0;
  std::ptrdiff_t candidates = 0;  ///< real rows
};

/// Evaluates points (xyz triples, n of them) against the cell's candidates, adds their
/// responsibility-weighted sums (r, r d, r d d^T upper, d = x - mean; same column layout as the
/// table, stride `stride`) into sums, and returns the sum over points of their log-likelihood.
/// scratch: at least 4 * (padded + 8) floats. Points whose every log-density is -inf add nothing.
using EStepCellFn = double (*)(const CellTable& cell, const float* xyz, std::size_t n, float* scratch, float* sums);

/// SSE2 build (any x86-64; portable vector extensions elsewhere).
double eStepCellBaseline(const CellTable& cell, const float* xyz, std::size_t n, float* scratch, float* sums);
/// AVX2+FMA build, or nullptr where it was not compiled.
EStepCellFn eStepCellAvx2();
/// The fastest build this CPU runs.
EStepCellFn eStepCellBest();

}  // namespace murmur::mapping::detail
