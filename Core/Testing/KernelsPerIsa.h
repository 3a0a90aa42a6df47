// Kernel pieces built once per instruction set for the tests (KernelsAvx2.cxx and
// KernelsAvx512.cxx, with the flags of Core's kernels of that set): the lanes' one-instruction
// forms run only there. Call them only where widestInstructionSet() allows.
#pragma once

#include "isokd/Camera.h"

namespace isokd::testing
{
#define ISOKD_TEST_KERNEL_FUNCTIONS                                                                                    \
  /* RayGenerator::blockOfRaysIn with the kernel's lanes for squares of pixels. */                                     \
  void blockOfRays(const RayGenerator& rays, int x, int y, int width, int height, RaysByComponent& out);               \
  /* The lanes of `from` (the kernel's widest: lanes() of them) set in `kept` moved to the front of `to`, and */       \
  /* 100 + their lane numbers to `lanes` (storeKept, storeKeptLanes). */                                               \
  void storeKept(double* to, int* lanes, const double* from, unsigned kept);                                           \
  int lanes();
namespace avx2
{
ISOKD_TEST_KERNEL_FUNCTIONS
}
namespace avx512
{
ISOKD_TEST_KERNEL_FUNCTIONS
}
#undef ISOKD_TEST_KERNEL_FUNCTIONS
} // namespace isokd::testing
