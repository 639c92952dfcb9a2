#include "robot_agent/mapping/em/estep_kernel.h"

namespace murmur::mapping::detail {

#define MURMUR_EM_WIDTH 4
#define MURMUR_EM_KERNEL eStepCellBaseline
#include "robot_agent/mapping/em/estep_kernel.inc"
#undef MURMUR_EM_KERNEL
#undef MURMUR_EM_WIDTH

EStepCellFn eStepCellBest() {
  static const EStepCellFn best = [] {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    if (eStepCellAvx2() != nullptr && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
      return eStepCellAvx2();
    }
#endif
    return &eStepCellBaseline;
  }();
  return best;
}

#ifndef MURMUR_EM_HAVE_AVX2
EStepCellFn eStepCellAvx2() { return nullptr; }
#endif

}  // namespace murmur::mapping::detail
