// The cells of the volume that may hold the surface, as 64-bit masks of 4x4x4-cell blocks
// computed once per set of iso-values, and a walk of a ray through the part of a block in a
// kD-tree leaf that visits only those cells.
//
// Block (bx, by, bz) covers cells [4bx, 4bx + 4) x ... ; bit x + 4y + 16z marks its local cell
// (x, y, z) when the cell's corner range holds an iso-value and its corners are finite (exactly
// the cell test's own rejection, so no cell the test would accept is left out). A ray walking
// a leaf then needs no 3-D DDA: along a ray whose direction has one sign per axis the cells (and
// the blocks) passed form a staircase, each step one cell (block) along one axis, so the sum of
// the coordinates counted along the ray's direction strictly grows. Visiting the leaf's blocks
// by their sum, and the marked cells of each block by theirs, visits them in the ray's order.
// Each cell's [tIn, tOut] comes from its own planes with the products walkCells takes
// ((plane - origin) * inverseDirection), so the cells the ray passes (tOut > tIn) get the same
// intervals, in the same order, hence the same hits, as in walkCells, for every method. Like
// walkCells, the walk skips the cells that the ray only touches along an edge or at a corner
// (tIn == tOut): there the staircase order would not be unique.
#pragma once

#include "kernels/KernelIsa.h"

#include "kernels/CellWalk.h"
#include "kernels/FirstHit.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <type_traits>

namespace isokd
{
// The blocks' layout and masks are one type for every kernel (CellMaskCache.h keeps them
// between frames), outside the instruction set's namespace.

/// Cells per axis of a cell block (a 64-bit cell mask).
constexpr int BlockSide = 4;
static_assert(BlockSide * BlockSide * BlockSide == 64, "a cell block's mask is 64 bits");

/// The bit of local cell (x, y, z) in a cell mask, and the local cell of a bit. The shifts and
/// masks below (and the lane walk of PacketCells.h) take this layout with 4 cells per axis.
constexpr int cellBit(int x, int y, int z)
{
  return x + BlockSide * y + BlockSide * BlockSide * z;
}
constexpr CellIndex localCell(int bit)
{
  return { bit & 3, bit >> 2 & 3, bit >> 4 };
}

/// The cell masks of a volume's blocks for one set of iso-values, filled lazily. Safe to fill
/// from several threads: a mask is computed from read-only data, so racing threads store the
/// same value.
class CellBlockMasks
{
public:
  explicit CellBlockMasks(const CellBox& cells)
    : cells_(cells)
  {
    for (int a = 0; a < 3; ++a)
    {
      blocks_[a] = (cells.hi[a] + BlockSide - 1) / BlockSide;
    }
    const std::size_t count = std::size_t(blocks_[0]) * blocks_[1] * blocks_[2];
    masks_.reset(new std::atomic<std::uint64_t>[count]());
    ready_.reset(new std::atomic<std::uint8_t>[count]());
  }

  /// The mask of block (bx, by, bz) (inside the volume's blocks).
  template<class T>
  std::uint64_t get(int bx, int by, int bz, const TypedVolume<T>& volume, const HitQuery& query)
  {
    const std::size_t n = (std::size_t(bz) * blocks_[1] + by) * blocks_[0] + bx;
    if (ready_[n].load(std::memory_order_acquire))
    {
      return masks_[n].load(std::memory_order_relaxed);
    }
    const std::uint64_t mask = compute(bx, by, bz, volume, query);
    masks_[n].store(mask, std::memory_order_relaxed);
    ready_[n].store(1, std::memory_order_release);
    return mask;
  }

private:
  template<class T>
  std::uint64_t compute(int bx, int by, int bz, const TypedVolume<T>& volume, const HitQuery& query) const
  {
    const int x0 = bx * BlockSide, y0 = by * BlockSide, z0 = bz * BlockSide;
    const int nx = std::min(x0 + BlockSide, cells_.hi[0]) - x0, ny = std::min(y0 + BlockSide, cells_.hi[1]) - y0;
    const int nz = std::min(z0 + BlockSide, cells_.hi[2]) - z0;
    std::uint64_t mask = 0;
    auto mark = [&](int x, int y, int z, double lo, double hi)
    {
      bool holds = false;
      for (int n = 0; n < query.isoCount; ++n)
      {
        holds = holds || (lo <= query.isoValues[n] && query.isoValues[n] <= hi);
      }
      mask |= std::uint64_t(holds) << cellBit(x, y, z);
    };
    if constexpr (std::is_integral_v<T>)
    {
      // Integers are always finite: each cell's corner range by separable pairwise min/max
      // over the block's points (x pairs, then y, then z), a third of the loads of 8 per cell.
      constexpr int P = BlockSide + 1;
      T lo[P][P][BlockSide], hi[P][P][BlockSide]; // [z][y][x]: min/max over the x pair
      for (int z = 0; z <= nz; ++z)
      {
        for (int y = 0; y <= ny; ++y)
        {
          const T* row = volume.data + volume.index(x0, y0 + y, z0 + z);
          for (int x = 0; x < nx; ++x)
          {
            lo[z][y][x] = std::min(row[x], row[x + 1]);
            hi[z][y][x] = std::max(row[x], row[x + 1]);
          }
        }
      }
      for (int z = 0; z <= nz; ++z)
      {
        for (int y = 0; y < ny; ++y)
        {
          for (int x = 0; x < nx; ++x)
          {
            lo[z][y][x] = std::min(lo[z][y][x], lo[z][y + 1][x]);
            hi[z][y][x] = std::max(hi[z][y][x], hi[z][y + 1][x]);
          }
        }
      }
      for (int z = 0; z < nz; ++z)
      {
        for (int y = 0; y < ny; ++y)
        {
          for (int x = 0; x < nx; ++x)
          {
            mark(
              x, y, z, double(std::min(lo[z][y][x], lo[z + 1][y][x])), double(std::max(hi[z][y][x], hi[z + 1][y][x])));
          }
        }
      }
    }
    else
    {
      for (int z = 0; z < nz; ++z)
      {
        for (int y = 0; y < ny; ++y)
        {
          for (int x = 0; x < nx; ++x)
          {
            double corners[8];
            volume.loadCorners(x0 + x, y0 + y, z0 + z, corners);
            const CornerRange range = cornerRange(corners);
            if (range.finite)
            {
              mark(x, y, z, range.min, range.max);
            }
          }
        }
      }
    }
    return mask;
  }

  CellBox cells_;
  int blocks_[3];
  std::unique_ptr<std::atomic<std::uint64_t>[]> masks_;
  std::unique_ptr<std::atomic<std::uint8_t>[]> ready_;
};

namespace detail
{
inline namespace ISOKD_KERNEL_ISA
{
/// For each direction octant (bit a set: the ray goes down axis a) and each step count s along
/// the ray (0..9), the bits of a block's cells whose coordinates, counted along the ray, sum to s.
struct BlockOrder
{
  std::uint64_t steps[8][3 * (BlockSide - 1) + 1];

  constexpr BlockOrder()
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
          sum += (octant >> a) & 1 ? BlockSide - 1 - c : c;
        }
        steps[octant][sum] |= std::uint64_t(1) << bit;
      }
    }
  }
};
inline constexpr BlockOrder blockOrder{};

/// Per-axis rows of a block's cells (bit c: local coordinate c) spread to the mask layout
/// x + 4y + 16z: every cell whose coordinate on that axis is in the row.
struct BlockRows
{
  std::uint64_t x[16], y[16], z[16];

  constexpr BlockRows()
    : x{}
    , y{}
    , z{}
  {
    for (int row = 0; row < 16; ++row)
    {
      for (int c = 0; c < BlockSide; ++c)
      {
        x[row] |= (row >> c & 1) ? 0x1111111111111111ull << c : 0;
        y[row] |= (row >> c & 1) ? 0x000F000F000F000Full << (4 * c) : 0;
        z[row] |= (row >> c & 1) ? 0xFFFFull << (16 * c) : 0;
      }
    }
  }
};
inline constexpr BlockRows blockRows{};
} // namespace ISOKD_KERNEL_ISA
} // namespace detail
inline namespace ISOKD_KERNEL_ISA
{

/// Calls `f(block, part)` for the blocks that `box` overlaps (block: its index; part: its cells
/// in `box`), in the order of any ray of direction octant `octant` (bit a set: the ray goes
/// down axis a), until `f` returns true; returns whether it did.
template<class F>
inline bool forEachBlock(const CellBox& box, int octant, F&& f)
{
  int first[3], count[3];
  for (int a = 0; a < 3; ++a)
  {
    first[a] = box.lo[a] / BlockSide;
    count[a] = (box.hi[a] - 1) / BlockSide - first[a] + 1;
  }
  const int lastSum = count[0] + count[1] + count[2] - 3;
  for (int sum = 0; sum <= lastSum; ++sum)
  {
    for (int si = 0; si < count[0]; ++si)
    {
      for (int sj = 0; sj < count[1]; ++sj)
      {
        const int sk = sum - si - sj;
        if (sk < 0 || sk >= count[2])
        {
          continue;
        }
        const int s[3] = { si, sj, sk };
        CellIndex block;
        CellBox part;
        for (int a = 0; a < 3; ++a)
        {
          block[a] = first[a] + ((octant >> a) & 1 ? count[a] - 1 - s[a] : s[a]);
          part.lo[a] = std::max(box.lo[a], BlockSide * block[a]);
          part.hi[a] = std::min(box.hi[a], BlockSide * (block[a] + 1));
        }
        if (f(block, part))
        {
          return true;
        }
      }
    }
  }
  return false;
}

/// The bits of a block's mask (block origin `origin`) that lie in `part`, a box inside it.
inline std::uint64_t blockCells(const CellIndex& origin, const CellBox& part)
{
  unsigned rows[3];
  for (int a = 0; a < 3; ++a)
  {
    rows[a] = ((1u << (part.hi[a] - origin[a])) - 1) & ~((1u << (part.lo[a] - origin[a])) - 1);
  }
  return detail::blockRows.x[rows[0]] & detail::blockRows.y[rows[1]] & detail::blockRows.z[rows[2]];
}

/// The smallest box of cells holding the marked cells of `mask` (not 0), a mask of the block at
/// cell `origin`.
inline CellBox markedBox(const CellIndex& origin, std::uint64_t mask)
{
  std::uint64_t x = mask | mask >> 32;
  x |= x >> 16;
  x |= x >> 8;
  x |= x >> 4;
  unsigned rows[3] = { unsigned(x & 15), 0u, 0u };
  for (int c = 0; c < BlockSide; ++c)
  {
    rows[1] |= (mask & (0x000F000F000F000Full << (4 * c))) ? 1u << c : 0u;
    rows[2] |= (mask & (0xFFFFull << (16 * c))) ? 1u << c : 0u;
  }
  CellBox box;
  for (int a = 0; a < 3; ++a)
  {
    box.lo[a] = origin[a] + __builtin_ctz(rows[a]);
    box.hi[a] = origin[a] + 32 - __builtin_clz(rows[a]);
  }
  return box;
}

/// A box `part` inside the block at cell `origin`, as rays from one point (`rayOrigin`) walk it:
/// per axis the offsets from that point to the part's planes, computed once for all those rays.
struct BlockPart
{
  CellIndex origin;
  CellBox part;
  double offsets[3][BlockSide + 1]; ///< [axis][plane - origin]: plane - rayOrigin, for all the block's planes

  BlockPart(const CellIndex& blockOrigin, const CellBox& box, const glm::dvec3& rayOrigin)
    : origin(blockOrigin)
    , part(box)
  {
    for (int a = 0; a < 3; ++a)
    {
      for (int p = 0; p <= BlockSide; ++p)
      {
        offsets[a][p] = double(origin[a] + p) - rayOrigin[a];
      }
    }
  }
};

/// Calls `visit(cell, tIn, tOut)` for the cells of `mask` (a CellBlockMasks mask of the block of
/// `block`) in its part that the ray passes between t0 and t1 (its interval clipped to the
/// part), in the ray's order, until `visit` returns true; returns whether one did. The ray must
/// start at the part's ray origin, and its direction components must all be non-zero.
template<class Visit>
inline bool walkMaskedCells(
  const IndexRay& ray, const BlockPart& block, double t0, double t1, std::uint64_t mask, Visit&& visit)
{
  // t of the part's planes per axis (the products walkCells takes: (plane - origin) *
  // inverseDirection); per axis the cells whose slab [in, out] meets [t0, t1]. The others
  // cannot give a hit: a cell's [tIn, tOut] lies in each of its slabs, and the cell test
  // examines only the part in [ray.tMin, ray.tMax] (t0 and t1 are the ray's interval clipped to
  // the part, whose faces' products bound the cells').
  const CellIndex& origin = block.origin;
  double planes[3][BlockSide + 1];
  int octant = 0, nearOffset[3];
  unsigned rows[3];
  for (int a = 0; a < 3; ++a)
  {
    const int first = block.part.lo[a] - origin[a], last = block.part.hi[a] - origin[a];
    for (int p = first; p <= last; ++p)
    {
      planes[a][p] = block.offsets[a][p] * ray.inverseDirection[a];
    }
    const bool down = ray.direction[a] < 0.0;
    octant |= down ? 1 << a : 0;
    nearOffset[a] = down ? 1 : 0;
    rows[a] = 0;
    for (int c = first; c < last; ++c)
    {
      const double in = planes[a][c + nearOffset[a]], out = planes[a][c + 1 - nearOffset[a]];
      rows[a] |= unsigned(out >= t0 && in <= t1) << c;
    }
  }
  std::uint64_t left =
    mask & detail::blockRows.x[rows[0]] & detail::blockRows.y[rows[1]] & detail::blockRows.z[rows[2]];
  for (const std::uint64_t step : detail::blockOrder.steps[octant])
  {
    if (!left)
    {
      return false;
    }
    std::uint64_t m = left & step;
    left &= ~step;
    for (; m; m &= m - 1)
    {
      const int bit = __builtin_ctzll(m);
      const auto [x, y, z] = localCell(bit);
      const double inX = planes[0][x + nearOffset[0]], outX = planes[0][x + 1 - nearOffset[0]];
      const double inY = planes[1][y + nearOffset[1]], outY = planes[1][y + 1 - nearOffset[1]];
      const double inZ = planes[2][z + nearOffset[2]], outZ = planes[2][z + 1 - nearOffset[2]];
      const double inXY = inX > inY ? inX : inY;
      const double tIn = inXY > inZ ? inXY : inZ;
      const double outXY = outX < outY ? outX : outY;
      const double tOut = outXY < outZ ? outXY : outZ;
      if (tOut > tIn && visit(CellIndex{ origin[0] + x, origin[1] + y, origin[2] + z }, tIn, tOut))
      {
        return true;
      }
    }
  }
  return false;
}

/// findFirstHit through the kD-tree, its leaves walked by the query's cell masks, for one ray:
/// the blocks of a leaf that the ray passes, in its order (the 3-D DDA over blocks), the marked
/// cells of each by walkMaskedCells. The same hit and intersect calls as findFirstHit (the cells
/// left out hold no iso-value, which the cell test rejects before an intersect call), fewer
/// cells visited. The occlusion rays' traversal; rays with a direction component of 0
/// (walkMaskedCells needs none) and queries without masks take findFirstHit.
template<class T>
Hit findFirstHitThroughMasks(const TypedVolume<T>& volume, const CellBox& cells, const IndexRay& ray,
  const HitQuery& query, TraversalCounters& counters)
{
  if (!query.blockMasks || query.acceleration != Acceleration::KdTree || ray.direction.x == 0.0 ||
    ray.direction.y == 0.0 || ray.direction.z == 0.0)
  {
    return findFirstHit(volume, cells, ray, query, counters);
  }
  Hit hit;
  double t0 = ray.tMin, t1 = ray.tMax;
  if (query.isoCount <= 0 || !ray.finite() || !clipToCellBox(ray, cells, t0, t1))
  {
    return hit;
  }
  const detail::CellTester<T, true> cellTest{ volume, ray, query, counters, hit };
  // A ray that starts on a cell's exit face (an occlusion ray behind its start cell) only
  // touches that cell there: left out (walkCells starts in that cell or the next, by the
  // direction's sign; either way no crossing lies in the touched face point's empty interval).
  const auto test = [&](const CellIndex& c, double tIn, double tOut)
  { return tOut > ray.tMin && cellTest(c, tIn, tOut); };
  detail::firstHitKdTree(ray, *query.tree, t0, t1, counters, query,
    [&](const CellBox& leaf, double tNear, double tFar)
    {
      CellBox blocks;
      for (int a = 0; a < 3; ++a)
      {
        blocks.lo[a] = leaf.lo[a] / BlockSide;
        blocks.hi[a] = (leaf.hi[a] + BlockSide - 1) / BlockSide;
      }
      // The blocks' [tIn, tOut] bound the ray's part in each: walkMaskedCells' slab cull may
      // take any interval that holds it (the cells' own intervals come from their planes).
      return walkCells(
        ray, blocks, tNear, tFar,
        [&](const CellIndex& block, double tIn, double tOut)
        {
          const CellIndex origin{ BlockSide * block[0], BlockSide * block[1], BlockSide * block[2] };
          CellBox part;
          for (int a = 0; a < 3; ++a)
          {
            part.lo[a] = std::max(leaf.lo[a], origin[a]);
            part.hi[a] = std::min(leaf.hi[a], origin[a] + BlockSide);
          }
          const std::uint64_t mask =
            query.blockMasks->get(block[0], block[1], block[2], volume, query) & blockCells(origin, part);
          return mask &&
            walkMaskedCells(
              ray, BlockPart(origin, part, ray.origin), std::max(tIn, tNear), std::min(tOut, tFar), mask, test);
        },
        BlockSide);
    });
  return hit;
}

} // namespace ISOKD_KERNEL_ISA
} // namespace isokd
