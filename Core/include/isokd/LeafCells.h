// The cells of a kD-tree leaf that may hold the surface, as a 64-bit mask computed once per
// frame, and a walk of a ray through a leaf that visits only those cells.
//
// A leaf of at most 4 cells per axis has at most 64 cells; bit x + 4y + 16z marks local cell
// (x, y, z) when its corner range holds an iso-value and its corners are finite (exactly the
// cell test's own rejection, so no cell the test would accept is left out). A ray walking the
// leaf then needs no 3-D DDA: along a ray whose direction has one sign per axis the cells
// passed form a staircase, each step one cell along one axis, so the sum of the cell's
// coordinates counted along the ray's direction strictly grows. Visiting the marked cells by
// that sum visits them in the ray's order. Each cell's [tIn, tOut] comes from its own planes
// with the products walkCells takes ((plane - origin) * inverseDirection), so the cells the ray
// passes (tOut >= tIn) get the same intervals, hence the same hits, as in walkCells.
// Cells that the ray only touches along an edge or at a corner (tIn == tOut) may be visited in
// another order than the DDA's; the exact method never hits on such a zero-length segment.
#pragma once

#include "isokd/FirstHit.h"

#include <atomic>
#include <cstdint>
#include <memory>

namespace isokd
{

/// Leaves up to this many cells per axis get a cell mask.
constexpr int MaskedLeafSide = 4;

/// Per-frame, lazily filled cell masks of a tree's leaves for one set of iso-values. Safe to
/// fill from several threads: a mask is computed from read-only data, so racing threads store
/// the same value.
class LeafCellMasks
{
public:
  explicit LeafCellMasks(std::size_t nodeCount)
    : masks_(new std::atomic<std::uint64_t>[nodeCount]())
    , ready_(new std::atomic<std::uint8_t>[nodeCount]())
  {
  }

  /// The mask of leaf `node` with box `box` (extents at most MaskedLeafSide).
  template<class T>
  std::uint64_t get(std::uint32_t node, const CellBox& box, const TypedVolume<T>& volume, const HitQuery& query)
  {
    if (ready_[node].load(std::memory_order_acquire))
    {
      return masks_[node].load(std::memory_order_relaxed);
    }
    const std::uint64_t mask = compute(box, volume, query);
    masks_[node].store(mask, std::memory_order_relaxed);
    ready_[node].store(1, std::memory_order_release);
    return mask;
  }

  static bool fits(const CellBox& box)
  {
    return box.extent(0) <= MaskedLeafSide && box.extent(1) <= MaskedLeafSide && box.extent(2) <= MaskedLeafSide;
  }

private:
  template<class T>
  static std::uint64_t compute(const CellBox& box, const TypedVolume<T>& volume, const HitQuery& query)
  {
    std::uint64_t mask = 0;
    for (int z = box.lo[2]; z < box.hi[2]; ++z)
    {
      for (int y = box.lo[1]; y < box.hi[1]; ++y)
      {
        for (int x = box.lo[0]; x < box.hi[0]; ++x)
        {
          double corners[8];
          volume.loadCorners(x, y, z, corners);
          const CornerRange range = cornerRange(corners);
          bool holds = false;
          for (int n = 0; n < query.isoCount; ++n)
          {
            holds = holds || (range.min <= query.isoValues[n] && query.isoValues[n] <= range.max);
          }
          if (range.finite && holds)
          {
            mask |= std::uint64_t(1) << ((x - box.lo[0]) + 4 * (y - box.lo[1]) + 16 * (z - box.lo[2]));
          }
        }
      }
    }
    return mask;
  }

  std::unique_ptr<std::atomic<std::uint64_t>[]> masks_;
  std::unique_ptr<std::atomic<std::uint8_t>[]> ready_;
};

namespace detail
{
/// For each direction octant (bit a set: the ray goes down axis a) and each step count s along
/// the ray (0..9), the bits of the cells whose coordinates, counted along the ray, sum to s.
struct LeafOrder
{
  std::uint64_t steps[8][3 * (MaskedLeafSide - 1) + 1];

  constexpr LeafOrder()
    : steps{}
  {
    for (int octant = 0; octant < 8; ++octant)
    {
      for (int bit = 0; bit < 64; ++bit)
      {
        int sum = 0;
        for (int a = 0; a < 3; ++a)
        {
          const int c = (bit >> (2 * a)) & 3;
          sum += (octant >> a) & 1 ? MaskedLeafSide - 1 - c : c;
        }
        steps[octant][sum] |= std::uint64_t(1) << bit;
      }
    }
  }
};
inline constexpr LeafOrder leafOrder{};

/// Per-axis rows of cells (bit c: local coordinate c) spread to the mask layout x + 4y + 16z:
/// every cell whose coordinate on that axis is in the row.
struct LeafRows
{
  std::uint64_t y[16], z[16];

  constexpr LeafRows()
    : y{}
    , z{}
  {
    for (int row = 0; row < 16; ++row)
    {
      for (int c = 0; c < MaskedLeafSide; ++c)
      {
        y[row] |= (row >> c & 1) ? 0x000F000F000F000Full << (4 * c) : 0;
        z[row] |= (row >> c & 1) ? 0xFFFFull << (16 * c) : 0;
      }
    }
  }
};
inline constexpr LeafRows leafRows{};
} // namespace detail

/// Calls `visit(cell, tIn, tOut)` for the cells of `mask` (a LeafCellMasks mask of `box`) that
/// the ray passes between t0 and t1 (its interval clipped to the box), in the ray's order,
/// until `visit` returns true; returns whether one did. The ray's direction components must
/// all be non-zero.
template<class Visit>
inline bool walkMaskedCells(
  const IndexRay& ray, const CellBox& box, double t0, double t1, std::uint64_t mask, Visit&& visit)
{
  // t of the planes lo + p, p = 0..MaskedLeafSide, per axis; per axis the cells whose slab
  // [in, out] meets [t0, t1]. The others cannot give a hit: a cell's [tIn, tOut] lies in each of
  // its slabs, and the cell test examines only the part in [ray.tMin, ray.tMax] (t0 and t1 are
  // the ray's interval clipped to the box, whose faces' products bound the cells' planes).
  double planes[3][MaskedLeafSide + 1];
  int octant = 0, nearOffset[3];
  unsigned rows[3];
  for (int a = 0; a < 3; ++a)
  {
    for (int p = 0; p <= box.extent(a); ++p)
    {
      planes[a][p] = (double(box.lo[a] + p) - ray.origin[a]) * ray.inverseDirection[a];
    }
    const bool down = ray.direction[a] < 0.0;
    octant |= down ? 1 << a : 0;
    nearOffset[a] = down ? 1 : 0;
    rows[a] = 0;
    for (int c = 0; c < box.extent(a); ++c)
    {
      const double in = planes[a][c + nearOffset[a]], out = planes[a][c + 1 - nearOffset[a]];
      rows[a] |= unsigned(out >= t0 && in <= t1) << c;
    }
  }
  mask &= rows[0] * 0x1111111111111111ull & detail::leafRows.y[rows[1]] & detail::leafRows.z[rows[2]];
  if (!mask)
  {
    return false;
  }
  for (const std::uint64_t step : detail::leafOrder.steps[octant])
  {
    for (std::uint64_t m = mask & step; m; m &= m - 1)
    {
      const int bit = __builtin_ctzll(m);
      const int x = bit & 3, y = (bit >> 2) & 3, z = bit >> 4;
      const double inX = planes[0][x + nearOffset[0]], outX = planes[0][x + 1 - nearOffset[0]];
      const double inY = planes[1][y + nearOffset[1]], outY = planes[1][y + 1 - nearOffset[1]];
      const double inZ = planes[2][z + nearOffset[2]], outZ = planes[2][z + 1 - nearOffset[2]];
      const double inXY = inX > inY ? inX : inY;
      const double tIn = inXY > inZ ? inXY : inZ;
      const double outXY = outX < outY ? outX : outY;
      const double tOut = outXY < outZ ? outXY : outZ;
      if (tOut >= tIn && visit(CellIndex{ box.lo[0] + x, box.lo[1] + y, box.lo[2] + z }, tIn, tOut))
      {
        return true;
      }
    }
  }
  return false;
}

} // namespace isokd
