// Body of the per-cell E-step kernel (estep_kernel.h), included once per instruction set with
// MURMUR_EM_WIDTH (floats per vector) and MURMUR_EM_KERNEL (function name) defined. Only GCC/Clang
// vector extensions and builtins: no inline functions shared with other translation units, so
// code built for AVX2 can never be linked into the baseline path.

namespace {

using VF = float __attribute__((vector_size(4 * MURMUR_EM_WIDTH), aligned(4)));
using VI = int __attribute__((vector_size(4 * MURMUR_EM_WIDTH), aligned(4)));
constexpr int kW = MURMUR_EM_WIDTH;

inline VF load(const float* p) { return *reinterpret_cast<const VF*>(p); }
inline void store(float* p, VF v) { *reinterpret_cast<VF*>(p) = v; }
inline VF splat(float x) { return VF{} + x; }
inline VF vmax(VF a, VF b) { return a > b ? a : b; }

// exp(x) for x in [-80, 0]: x = n ln2 + r with |r| <= ln2 / 2 (two-part ln2), exp(r) by the
// classic Cephes expf polynomial (relative error ~2e-7), 2^n put into the exponent bits.
inline VF vexp(VF x) {
  const VF t = x * 1.44269504088896341F;
  const VF n = (t + 12582912.0F) - 12582912.0F;  // round to nearest (1.5 * 2^23 trick)
  const VF r = x - n * 0.693359375F + n * 2.12194440e-4F;
  VF p = splat(1.9875691500e-4F);
  p = p * r + 1.3981999507e-3F;
  p = p * r + 8.3334519073e-3F;
  p = p * r + 4.1665795894e-2F;
  p = p * r + 1.6666665459e-1F;
  p = p * r + 5.0000001201e-1F;
  p = p * r * r + r + 1.0F;
  const VI bits = (__builtin_convertvector(n, VI) + 127) << 23;
  VF scale;
  __builtin_memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

// Horizontal reductions in log2(width) shuffle steps.
inline float hmax(VF v) {
  for (int step = kW / 2; step > 0; step /= 2) {
    VF shifted;
    for (int w = 0; w < kW; ++w) shifted[w] = v[(w + step) % kW];
    v = vmax(v, shifted);
  }
  return v[0];
}
inline float hsum(VF v) {
  for (int step = kW / 2; step > 0; step /= 2) {
    VF shifted;
    for (int w = 0; w < kW; ++w) shifted[w] = v[(w + step) % kW];
    v += shifted;
  }
  return v[0];
}

}  // namespace

// Points are taken kPair at a time: their dependency chains (max, exp, sum, divide) interleave
// and the shared sums are loaded and stored once per pair.
double MURMUR_EM_KERNEL(const CellTable& cell, const float* xyz, std::size_t n, float* scratch, float* sums) {
  constexpr int kPair = 4;
  const std::ptrdiff_t s = cell.stride;
  const float* T = cell.table;
  const std::ptrdiff_t kp = (cell.candidates + kW - 1) / kW * kW;
  double ll = 0.0;
  double product = 1.0;  // log of normalisers batched: 64 sums in [1, 512] stay within double range
  int batched = 0;
  for (std::size_t i = 0; i < n; i += kPair) {
    const int m = n - i >= static_cast<std::size_t>(kPair) ? kPair : static_cast<int>(n - i);
    float px[kPair];
    float py[kPair];
    float pz[kPair];
    for (int p = 0; p < kPair; ++p) {
      const std::size_t at = i + static_cast<std::size_t>(p < m ? p : 0);
      px[p] = xyz[3 * at];
      py[p] = xyz[3 * at + 1];
      pz[p] = xyz[3 * at + 2];
    }
    float* lp[kPair];
    for (int p = 0; p < kPair; ++p) lp[p] = scratch + p * kp;
    VF best_v[kPair];
    for (int p = 0; p < kPair; ++p) best_v[p] = splat(-__builtin_inff());
    for (std::ptrdiff_t k = 0; k < kp; k += kW) {
      const VF mx = load(T + k);
      const VF my = load(T + s + k);
      const VF mz = load(T + 2 * s + k);
      for (int p = 0; p < kPair; ++p) {
        const VF dx = px[p] - mx;
        const VF dy = py[p] - my;
        const VF dz = pz[p] - mz;
        const VF q = load(T + 3 * s + k) * dx * dx + load(T + 4 * s + k) * dy * dy + load(T + 5 * s + k) * dz * dz +
                     load(T + 6 * s + k) * dx * dy + load(T + 7 * s + k) * dx * dz + load(T + 8 * s + k) * dy * dz;
        const VF l = load(T + 9 * s + k) - 0.5F * q;
        store(lp[p] + k, l);
        best_v[p] = vmax(best_v[p], l);
      }
    }
    float weight[kPair];  // 1 / normaliser, 0 for a point that carries no weight
    for (int p = 0; p < kPair; ++p) {
      const float best = hmax(best_v[p]);
      if (p >= m || !__builtin_isfinite(best)) {
        weight[p] = 0.0F;
        for (std::ptrdiff_t k = 0; k < kp; k += kW) store(lp[p] + k, VF{});
        continue;
      }
      // Clamped at -80: far candidates give a tiny normal float, never a (slow) denormal.
      VF sum_v = VF{};
      for (std::ptrdiff_t k = 0; k < kp; k += kW) {
        const VF e = vexp(vmax(load(lp[p] + k) - best, splat(-80.0F)));
        store(lp[p] + k, e);
        sum_v += e;
      }
      const float total = hsum(sum_v);
      weight[p] = 1.0F / total;
      ll += static_cast<double>(best);
      product *= static_cast<double>(total);
      if (++batched == 64) {
        ll += __builtin_log(product);
        product = 1.0;
        batched = 0;
      }
    }
    for (std::ptrdiff_t k = 0; k < kp; k += kW) {
      const VF mx = load(T + k);
      const VF my = load(T + s + k);
      const VF mz = load(T + 2 * s + k);
      VF acc[10];
      for (VF& a : acc) a = VF{};
      for (int p = 0; p < kPair; ++p) {
        const VF r = load(lp[p] + k) * weight[p];
        const VF dx = px[p] - mx;
        const VF dy = py[p] - my;
        const VF dz = pz[p] - mz;
        const VF rx = r * dx;
        const VF ry = r * dy;
        const VF rz = r * dz;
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
      for (int a = 0; a < 10; ++a) store(sums + a * s + k, load(sums + a * s + k) + acc[a]);
    }
  }
  return ll + __builtin_log(product);
}
