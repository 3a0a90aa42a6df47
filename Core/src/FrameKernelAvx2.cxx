// Core's frame kernel for AVX2 (CMake builds this file with -mavx2).
#define ISOKD_KERNEL_ISA avx2
#include "kernels/FrameKernel.h"

#if !defined(__AVX2__)
#error "FrameKernelAvx2.cxx must be compiled for its instruction set (Core/CMakeLists.txt)"
#endif

isokd::RenderStatistics isokd::detail::traceFrameAvx2(const FrameJob& job)
{
  RenderStatistics statistics = traceFrame(job);
  statistics.kernel = nameOf(InstructionSet::Avx2);
  return statistics;
}
