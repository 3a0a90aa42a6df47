// Summed-area table build: the indicator per cell, then prefix sums along x, y and z, each
// pass parallel over independent lines (integer sums: identical for any thread count).
#include "kernels/SummedAreaTable.h"

#include "isokd/Threads.h"

#include <chrono>

namespace isokd
{

SummedAreaTable::SummedAreaTable(const VolumeView& volume, double iso, int threads)
{
  volume.validate();
  const auto start = std::chrono::steady_clock::now();
  cells_ = volume.cells().hi;
  const std::int64_t sy = cells_[0] + 1, sz = sy * (cells_[1] + 1);
  if (std::int64_t(cells_[0]) * cells_[1] * cells_[2] > std::int64_t(UINT32_MAX))
  {
    throw InvalidInput("volume too large for the summed-area table (more than 2^32 cells)");
  }
  sums_.assign(std::size_t(sz * (cells_[2] + 1)), 0u);
  const int n = resolveThreads(threads);
  // Step 1: indicator of cell (i,j,k) at entry (i+1, j+1, k+1).
  dispatchScalarType(volume.type,
    [&](auto tag)
    {
      const TypedVolume<decltype(tag)> typed(volume);
#pragma omp parallel for schedule(static) num_threads(n)
      for (int k = 0; k < cells_[2]; ++k)
      {
        for (int j = 0; j < cells_[1]; ++j)
        {
          std::uint32_t* row = sums_.data() + (k + 1) * sz + (j + 1) * sy + 1;
          for (int i = 0; i < cells_[0]; ++i)
          {
            double c[8];
            typed.loadCorners(i, j, k, c);
            const CornerRange r = cornerRange(c);
            row[i] = r.finite && r.min <= iso && iso <= r.max ? 1u : 0u;
          }
        }
      }
    });
  // Step 2: prefix sums along x (per row), y (per column), z (per pillar).
#pragma omp parallel for schedule(static) num_threads(n)
  for (int k = 1; k <= cells_[2]; ++k)
  {
    for (int j = 1; j <= cells_[1]; ++j)
    {
      std::uint32_t* row = sums_.data() + k * sz + j * sy;
      for (int i = 1; i <= cells_[0]; ++i)
      {
        row[i] += row[i - 1];
      }
    }
    for (int j = 1; j <= cells_[1]; ++j)
    {
      std::uint32_t* row = sums_.data() + k * sz + j * sy;
      const std::uint32_t* below = row - sy;
      for (int i = 0; i <= cells_[0]; ++i)
      {
        row[i] += below[i];
      }
    }
  }
  for (int k = 1; k <= cells_[2]; ++k)
  {
    std::uint32_t* slice = sums_.data() + k * sz;
    const std::uint32_t* previous = slice - sz;
#pragma omp parallel for schedule(static) num_threads(n)
    for (std::int64_t e = 0; e < sz; ++e)
    {
      slice[e] += previous[e];
    }
  }
  seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace isokd
