// Build of the uniform macro-cell grid: one parallel pass over the bricks.
#include "isokd/MacroCellGrid.h"

#include "isokd/Threads.h"

#include <algorithm>
#include <chrono>

namespace isokd
{

MacroCellGrid::MacroCellGrid(const VolumeView& volume, int brickSize, int threads)
  : brickSize_(brickSize)
{
  volume.validate();
  if (brickSize < 1)
  {
    throw InvalidInput("macro-cell size must be at least 1 cell, got " + std::to_string(brickSize));
  }
  const auto start = std::chrono::steady_clock::now();
  const CellBox cells = volume.cells();
  // A brick larger than the volume is the whole volume: clamping keeps every brick coordinate
  // times brickSize inside the volume's (int) cell range, whatever size was asked for.
  brickSize_ = std::min(brickSize, cells.extent(cells.largestAxis()));
  brickSize = brickSize_;
  for (int a = 0; a < 3; ++a)
  {
    bricks_[a] = int((std::int64_t(cells.hi[a]) + brickSize - 1) / brickSize);
  }
  const std::int64_t count = std::int64_t(bricks_[0]) * bricks_[1] * bricks_[2];
  ranges_.resize(count);
  dispatchScalarType(volume.type,
    [&](auto tag)
    {
      const TypedVolume<decltype(tag)> typed(volume);
#pragma omp parallel for schedule(dynamic, 16) num_threads(resolveThreads(threads))
      for (std::int64_t n = 0; n < count; ++n)
      {
        const int bi = int(n % bricks_[0]), bj = int((n / bricks_[0]) % bricks_[1]),
                  bk = int(n / (std::int64_t(bricks_[0]) * bricks_[1]));
        CellBox box{ { bi * brickSize, bj * brickSize, bk * brickSize }, {} };
        for (int a = 0; a < 3; ++a)
        {
          box.hi[a] = std::min(box.lo[a] + brickSize, cells.hi[a]);
        }
        ranges_[n] = pointRange(typed, box);
      }
    });
  statistics_.nodes = count;
  statistics_.leaves = count;
  statistics_.maxDepth = 1;
  statistics_.bytes = std::int64_t(ranges_.size() * sizeof(ValueInterval));
  statistics_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace isokd
