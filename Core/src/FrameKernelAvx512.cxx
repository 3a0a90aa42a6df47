// Core's frame kernel for AVX-512 F, DQ, BW and VL (CMake builds this file with -mavx512f -mavx512dq -mavx512bw
// -mavx512vl).
#define ISOKD_KERNEL_ISA avx512
#include "kernels/FrameKernel.h"

#if !defined(__AVX512F__)
#error "FrameKernelAvx512.cxx must be compiled for its instruction set (Core/CMakeLists.txt)"
#endif

isokd::RenderStatistics isokd::detail::traceFrameAvx512(const FrameJob& job)
{
  RenderStatistics statistics = traceFrame(job);
  statistics.kernel = nameOf(InstructionSet::Avx512);
  return statistics;
}
