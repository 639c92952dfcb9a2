// Compiled with -mavx2 -mfma (see CMakeLists.txt) and only called after a CPU feature check.
#include "robot_agent/mapping/em/estep_kernel.h"

namespace murmur::mapping::detail {
namespace avx2 {

#define MURMUR_EM_WIDTH 8
#define MURMUR_EM_KERNEL eStepCell
#include "robot_agent/mapping/em/estep_kernel.inc"
#undef MURMUR_EM_KERNEL
#undef MURMUR_EM_WIDTH

}  // namespace avx2

EStepCellFn eStepCellAvx2() { return &avx2::eStepCell; }

}  // namespace murmur::mapping::detail
