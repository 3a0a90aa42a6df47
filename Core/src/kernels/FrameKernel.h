// The frame kernel: the traced region in tiles of 8x8-pixel blocks (in groups of 4x4 whose
// packets descend the tree together) over OpenMP threads (dynamic schedule), each block traced
// by FrameTracer.h. Included once per instruction set by src/FrameKernel*.cxx (KernelIsa.h).
#pragma once

#include "isokd/Threads.h"
#include "kernels/FrameJob.h"
#include "kernels/FrameTracer.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <omp.h>

namespace isokd::detail
{
inline namespace ISOKD_KERNEL_ISA
{
#pragma omp declare reduction(sum:TraversalCounters : omp_out += omp_in)

/// The traced region in square tiles of whole groups of pixel blocks (`step` pixels a side):
/// the packets and their groups are the image's fixed grids whatever the tile size, so counters
/// (node tests) do not depend on it either. The tiles in row-major order are dealt out from one
/// band per thread in turn: the tiles the threads take at the same moment lie in different
/// bands, not side by side, where they would write the same cache lines.
struct TileGrid
{
  TileGrid(const PixelRect& traced, int tileSize, int step, int threads)
    : region(traced)
  {
    // A tile larger than the region is the region: clamped first, so rounding up cannot overflow.
    const int wanted = std::min(tileSize, std::max(region.x1 - region.x0, region.y1 - region.y0) + step);
    tile = (wanted + step - 1) / step * step;
    tilesX = (region.x1 - region.x0 + tile - 1) / tile;
    count = tilesX * ((region.y1 - region.y0 + tile - 1) / tile);
    bands = std::max(1, std::min(threads, count));
    bandTiles = (count + bands - 1) / bands;
  }
  int slots() const { return bands * bandTiles; }
  /// The tile dealt out in slot t; -1 for the last band's unused slots.
  int tileOfSlot(int t) const
  {
    const int index = (t % bands) * bandTiles + t / bands;
    return index < count ? index : -1;
  }
  PixelRect rect(int index) const
  {
    PixelRect r;
    r.x0 = region.x0 + (index % tilesX) * tile;
    r.y0 = region.y0 + (index / tilesX) * tile;
    r.x1 = std::min(r.x0 + tile, region.x1);
    r.y1 = std::min(r.y0 + tile, region.y1);
    return r;
  }

  PixelRect region;
  int tile, tilesX, count, bands, bandTiles;
};

template<class T>
RenderStatistics traceTyped(const FrameJob& job)
{
  const RenderSettings& settings = job.settings;
  RenderedImage& image = job.image;
  using Tracer = FrameTracer<T>;
  const Tracer tracer(job.volume, job.accelerator, job.rays, settings, image);
  const bool packets = settings.coherentPackets;
  const int step = packets ? Tracer::GroupSide : 1;
  const int threads = resolveThreads(settings.threads);
  const TileGrid tiles(image.traced, settings.tileSize, step, threads);
  std::atomic<int> tilesDone{ 0 };
  std::exception_ptr progressError; // written by thread 0 only
  TraversalCounters total;
  std::int64_t hitCount = 0;

#pragma omp parallel num_threads(threads) reduction(sum : total) reduction(+ : hitCount)
  {
    // The arrays a thread's blocks work in, made once per thread (each block writes what it
    // reads: default-initialised).
    const std::unique_ptr<typename Tracer::Workspace> workspace(new typename Tracer::Workspace);
#pragma omp for schedule(dynamic, 1)
    for (int t = 0; t < tiles.slots(); ++t)
    {
      const int index = tiles.tileOfSlot(t);
      if (index < 0)
      {
        continue;
      }
      TraversalCounters counters;
      const PixelRect r = tiles.rect(index);
      // Groups of blocks of PacketSide^2 pixels, each block's rays traced as one packet (the
      // same hits as one by one), the group's packets descending the tree together; or single rays.
      for (int by = r.y0; by < r.y1; by += step)
      {
        for (int bx = r.x0; bx < r.x1; bx += step)
        {
          hitCount += packets ? tracer.traceGroup(bx, by, r.x1, r.y1, *workspace, counters)
                              : tracer.tracePixel(bx, by, *workspace, counters);
        }
      }
      total += counters;
      const int done = ++tilesDone;
      if (settings.progress && omp_get_thread_num() == 0 && !progressError)
      {
        // An exception must not leave the OpenMP region (that terminates the process): keep it,
        // stop reporting, and rethrow it once the region has ended.
        try
        {
          settings.progress(double(done) / tiles.count);
        }
        catch (...)
        {
          progressError = std::current_exception();
        }
      }
    }
  }
  if (progressError)
  {
    std::rethrow_exception(progressError);
  }
  if (settings.progress)
  {
    settings.progress(1.0); // thread 0 may not have finished the last tile
  }
  RenderStatistics statistics;
  statistics.counters = total;
  statistics.hits = hitCount;
  statistics.rays = std::int64_t(image.width) * image.height;
  return statistics;
}

/// The frame of `job`, typed once.
inline RenderStatistics traceFrame(const FrameJob& job)
{
  return dispatchScalarType(job.volume.type, [&](auto tag) { return traceTyped<decltype(tag)>(job); });
}
} // namespace ISOKD_KERNEL_ISA
} // namespace isokd::detail
