// Body of the per-cell E-step kernel (estep_kernel.h), included once per instruction set with
// MURMUR_EM_WIDTH (floats per vector) and MURMUR_EM_KERNEL (function name) defined. Only GCC/Clang
// vector extensions and builtins: no inline functions shared with other translation units, so
// code built for AVX2 can never be linked into the baseline path.

namespace {

constexpr int kW = MURMUR_EM_WIDTH;
using VF = float __attribute__((vector_size(4 * kW), aligned(4)));  // full vector
using VI = int __attribute__((vector_size(4 * kW), aligned(4)));
using HF = float __attribute__((vector_size(16), aligned(4)));      // 4-float tail
using HI = int __attribute__((vector_size(16), aligned(4)));

template <class V>
inline V load(const float* p) {
  return *reinterpret_cast<const V*>(p);
}
template <class V>
inline void store(float* p, V v) {
  *reinterpret_cast<V*>(p) = v;
}
template <class V>
inline V splat(float x) {
  return V{} + x;
}
template <class V>
inline V vmax(V a, V b) {
  return a > b ? a : b;
}

// exp(x) for x in [-80, 0]: x = n ln2 + r with |r| <= ln2 / 2 (two-part ln2), exp(r) by the
// classic Cephes expf polynomial (relative error ~2e-7), 2^n put into the exponent bits.
template <class V, class I>
inline V vexp(V x) {
  const V t = x * 1.44269504088896341F;
  const V n = (t + 12582912.0F) - 12582912.0F;  // round to nearest (1.5 * 2^23 trick)
  const V r = x - n * 0.693359375F + n * 2.12194440e-4F;
  V p = splat<V>(1.9875691500e-4F);
  p = p * r + 1.3981999507e-3F;
  p = p * r + 8.3334519073e-3F;
  p = p * r + 4.1665795894e-2F;
  p = p * r + 1.6666665459e-1F;
  p = p * r + 5.0000001201e-1F;
  p = p * r * r + r + 1.0F;
  const I bits = (__builtin_convertvector(n, I) + 127) << 23;
  V scale;
  __builtin_memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

// Horizontal reductions in log2(width) shuffle steps.
template <class V>
inline float hmax(V v) {
  constexpr int w_n = static_cast<int>(sizeof(V) / 4);
  for (int step = w_n / 2; step > 0; step /= 2) {
    V shifted;
    for (int w = 0; w < w_n; ++w) shifted[w] = v[(w + step) % w_n];
    v = vmax(v, shifted);
  }
  return v[0];
}
template <class V>
inline float hsum(V v) {
  constexpr int w_n = static_cast<int>(sizeof(V) / 4);
  for (int step = w_n / 2; step > 0; step /= 2) {
    V shifted;
    for (int w = 0; w < w_n; ++w) shifted[w] = v[(w + step) % w_n];
    v += shifted;
  }
  return v[0];
}

constexpr int kPoints = 4;  // points interleaved per step

// Pass 1 over one vector of candidates at row k: log-densities of the points into lp, running max.
template <class V>
inline void logDensities(const float* T, std::ptrdiff_t s, std::ptrdiff_t k, const float* px, const float* py,
                         const float* pz, float* const* lp, V* best) {
  const V mx = load<V>(T + k);
  const V my = load<V>(T + s + k);
  const V mz = load<V>(T + 2 * s + k);
  for (int p = 0; p < kPoints; ++p) {
    const V dx = px[p] - mx;
    const V dy = py[p] - my;
    const V dz = pz[p] - mz;
    const V q = load<V>(T + 3 * s + k) * dx * dx + load<V>(T + 4 * s + k) * dy * dy +
                load<V>(T + 5 * s + k) * dz * dz + load<V>(T + 6 * s + k) * dx * dy +
                load<V>(T + 7 * s + k) * dx * dz + load<V>(T + 8 * s + k) * dy * dz;
    const V l = load<V>(T + 9 * s + k) - 0.5F * q;
    store(lp[p] + k, l);
    best[p] = vmax(best[p], l);
  }
}

// Pass 2 for one point and vector: exp relative to the best, clamped at -80 so that far
// candidates give a tiny normal float, never a (slow) denormal.
template <class V, class I>
inline V expRelative(float* lp, std::ptrdiff_t k, float best) {
  const V e = vexp<V, I>(vmax(load<V>(lp + k) - best, splat<V>(-80.0F)));
  store(lp + k, e);
  return e;
}

// Pass 3 over one vector: the points' responsibility-weighted statistics into sums.
template <class V>
inline void accumulate(const float* T, std::ptrdiff_t s, std::ptrdiff_t k, const float* px, const float* py,
                       const float* pz, float* const* lp, const float* weight, float* sums) {
  const V mx = load<V>(T + k);
  const V my = load<V>(T + s + k);
  const V mz = load<V>(T + 2 * s + k);
  V acc[10] = {};
  for (int p = 0; p < kPoints; ++p) {
    const V r = load<V>(lp[p] + k) * weight[p];
    const V dx = px[p] - mx;
    const V dy = py[p] - my;
    const V dz = pz[p] - mz;
    const V rx = r * dx;
    const V ry = r * dy;
    const V rz = r * dz;
    acc[0] += r;
    acc[1] += rx;
    acc[2] += ry;
    acc[3] += rz;
    acc[4] += rx * dx;
    acc[5] += rx * dy;
    acc[6] += rx * dz;
    acc[7] += ry * dy;
    acc[8] += ry * dz;
    acc[9] += rz * dz;
  }
  for (int a = 0; a < 10; ++a) store(sums + a * s + k, load<V>(sums + a * s + k) + acc[a]);
}

}  // namespace

// Points are taken kPoints at a time: their dependency chains (max, exp, sum, divide) interleave
// and the shared sums are loaded and stored once per group. Candidates go kW at a time, with a
// 4-wide tail when at most 4 remain (less padding work for the common 9-12 candidates).
double MURMUR_EM_KERNEL(const CellTable& cell, const float* xyz, std::size_t n, float* scratch, float* sums) {
  const std::ptrdiff_t s = cell.stride;
  const float* T = cell.table;
  const std::ptrdiff_t full = cell.candidates / kW * kW;
  const std::ptrdiff_t rest = cell.candidates - full;
  const bool half_tail = kW > 4 && rest > 0 && rest <= 4;
  const std::ptrdiff_t kp = rest == 0 || half_tail ? full : full + kW;  // end of full vectors
  const std::ptrdiff_t stride_lp = full + kW;
  double ll = 0.0;
  double product = 1.0;  // log of normalisers batched: 64 sums in [1, 512] stay within double range
  int batched = 0;
  for (std::size_t i = 0; i < n; i += kPoints) {
    const int m = n - i >= static_cast<std::size_t>(kPoints) ? kPoints : static_cast<int>(n - i);
    float px[kPoints];
    float py[kPoints];
    float pz[kPoints];
    float* lp[kPoints];
    VF best_v[kPoints];
    HF best_h[kPoints];
    for (int p = 0; p < kPoints; ++p) {
      const std::size_t at = i + static_cast<std::size_t>(p < m ? p : 0);
      px[p] = xyz[3 * at];
      py[p] = xyz[3 * at + 1];
      pz[p] = xyz[3 * at + 2];
      lp[p] = scratch + p * stride_lp;
      best_v[p] = splat<VF>(-__builtin_inff());
      best_h[p] = splat<HF>(-__builtin_inff());
    }
    for (std::ptrdiff_t k = 0; k < kp; k += kW) logDensities<VF>(T, s, k, px, py, pz, lp, best_v);
    if (half_tail) logDensities<HF>(T, s, kp, px, py, pz, lp, best_h);
    float weight[kPoints];  // 1 / normaliser, 0 for a point that carries no weight
    for (int p = 0; p < kPoints; ++p) {
      const float bv = hmax(best_v[p]);
      const float bh = hmax(best_h[p]);
      const float best = bv > bh ? bv : bh;
      if (p >= m || !__builtin_isfinite(best)) {
        weight[p] = 0.0F;
        continue;
      }
      VF sum_v = VF{};
      for (std::ptrdiff_t k = 0; k < kp; k += kW) sum_v += expRelative<VF, VI>(lp[p], k, best);
      float total = hsum(sum_v);
      if (half_tail) total += hsum(expRelative<HF, HI>(lp[p], kp, best));
      weight[p] = 1.0F / total;
      ll += static_cast<double>(best);
      product *= static_cast<double>(total);
      if (++batched == 64) {
        ll += __builtin_log(product);
        product = 1.0;
        batched = 0;
      }
    }
    for (int p = 0; p < kPoints; ++p) {  // a point without weight must add exact zeros
      if (weight[p] != 0.0F) continue;
      for (std::ptrdiff_t k = 0; k < stride_lp; ++k) lp[p][k] = 0.0F;
    }
    for (std::ptrdiff_t k = 0; k < kp; k += kW) accumulate<VF>(T, s, k, px, py, pz, lp, weight, sums);
    if (half_tail) accumulate<HF>(T, s, kp, px, py, pz, lp, weight, sums);
  }
  return ll + __builtin_log(product);
}
