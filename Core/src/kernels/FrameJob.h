// One frame as render() hands it to a kernel, and the kernels: the same code (FrameKernel.h)
// compiled once per instruction set (src/FrameKernel*.cxx), chosen per frame in RayCaster.cxx.
#pragma once

#include "isokd/RayCaster.h"

namespace isokd::detail
{
/// What a kernel traces: the checked inputs, and the image whose pixels outside the traced
/// region are already written.
struct FrameJob
{
  const VolumeView& volume;
  const Accelerator& accelerator;
  const RayGenerator& rays;
  const RenderSettings& settings;
  RenderedImage& image;
};

RenderStatistics traceFrameSse2(const FrameJob& job);
#if defined(ISOKD_X86_KERNELS)
RenderStatistics traceFrameAvx2(const FrameJob& job);
RenderStatistics traceFrameAvx512(const FrameJob& job);
#endif
} // namespace isokd::detail
