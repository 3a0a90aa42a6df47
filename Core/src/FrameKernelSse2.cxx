// Core's frame kernel for the baseline (SSE2 on x86-64; any CPU elsewhere).
#define ISOKD_KERNEL_ISA sse2
#include "kernels/FrameKernel.h"

isokd::RenderStatistics isokd::detail::traceFrameSse2(const FrameJob& job)
{
  RenderStatistics statistics = traceFrame(job);
  statistics.kernel = nameOf(InstructionSet::Sse2);
  return statistics;
}
