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
} // namespace detail

/// The cells of a box (at most MaskedLeafSide per axis, layout of LeafCellMasks) within the
/// bounding box of the ray's segment [t0, t1], widened by far more than the rounding of the
/// segment's end points: every cell the segment passes, and a few more.
inline std::uint64_t segmentBoxCells(const IndexRay& ray, const CellBox& box, double t0, double t1)
{
  std::uint64_t rows[3];
  for (int a = 0; a < 3; ++a)
  {
    const double p0 = ray.origin[a] + t0 * ray.direction[a], p1 = ray.origin[a] + t1 * ray.direction[a];
    const double margin = 1e-9 * (std::fabs(ray.origin[a]) + std::fabs(p0) + std::fabs(p1) + 1.0);
    // Local coordinates clamped to [-0.5, side + 0.5] before the conversion to int (which
    // truncates: +1 then -1 makes it a floor for values above -1).
    auto local = [&](double p)
    {
      const double l = p - box.lo[a];
      return int((l < -0.5 ? -0.5 : (l > MaskedLeafSide + 0.5 ? MaskedLeafSide + 0.5 : l)) + 1.0) - 1;
    };
    int lo = local((p0 < p1 ? p0 : p1) - margin), hi = local((p0 < p1 ? p1 : p0) + margin);
    lo = lo < 0 ? 0 : lo;
    hi = hi > box.extent(a) - 1 ? box.extent(a) - 1 : hi;
    rows[a] = hi < lo ? 0 : ((2u << hi) - 1) & ~((1u << lo) - 1); // bits lo..hi
  }
  // Spread the per-axis rows to bit x + 4y + 16z.
  std::uint64_t x = rows[0] * 0x1111111111111111ull;
  std::uint64_t y = 0, z = 0;
  for (int c = 0; c < MaskedLeafSide; ++c)
  {
    y |= (rows[1] >> c & 1) ? 0x000F000F000F000Full << (4 * c) : 0;
    z |= (rows[2] >> c & 1) ? 0xFFFFull << (16 * c) : 0;
  }
  return x & y & z;
}

/// Calls `visit(cell, tIn, tOut)` for the cells of `mask` (a LeafCellMasks mask of `box`) that
/// the ray passes between t0 and t1 (its interval clipped to the box), in the ray's order,
/// until `visit` returns true; returns whether one did. The ray's direction components must
/// all be non-zero.
template<class Visit>
inline bool walkMaskedCells(
  const IndexRay& ray, const CellBox& box, double t0, double t1, std::uint64_t mask, Visit&& visit)
{
  mask &= segmentBoxCells(ray, box, t0, t1);
  if (!mask)
  {
    return false;
  }
  // t of the planes lo + p, p = 0..MaskedLeafSide, per axis.
  double planes[3][MaskedLeafSide + 1];
  int octant = 0, nearOffset[3];
  for (int a = 0; a < 3; ++a)
  {
    for (int p = 0; p <= box.extent(a); ++p)
    {
      planes[a][p] = (double(box.lo[a] + p) - ray.origin[a]) * ray.inverseDirection[a];
    }
    const bool down = ray.direction[a] < 0.0;
    octant |= down ? 1 << a : 0;
    nearOffset[a] = down ? 1 : 0;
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
