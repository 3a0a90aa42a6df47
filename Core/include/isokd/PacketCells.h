// The marked cells of one 4x4x4 block (LeafCells.h) for all rays of a packet at once: cell by
// cell in the rays' order (the block's steps), a group of rays at a time in the lanes of a vector.
//
// One ray at a time, each cell it passes costs the plane products, the corner loads and the
// cubic's set-up, and a branch on the exact method's rejection that is hard to predict. Here a
// cell's corners are loaded once for all rays, and for each group of rays the lanes compute what
// walkMaskedCells, CellTester and intersectExact compute for one: the slab products and the
// cull of the part's rows, the cell's [tIn, tOut], its clip to the ray's interval, the entry
// point and chord, the cubic and its Bernstein bounds, with the same operations in the same
// order, so every value is the single-ray one to the last bit. Each ray passes at most one cell
// of a step (LeafCells.h), so taking the steps in order gives each ray its cells in its order;
// and the rays a step's cells do not reject can be solved together, their roots refined in the
// lanes too (firstRootsOfCubicsIn), before any of them is visited.
#pragma once

#include "isokd/CellIntersection.h"
#include "isokd/Lanes.h"
#include "isokd/LeafCells.h"
#include "isokd/PacketBounds.h"

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace isokd::detail
{
// The lane types are used only inside functions inlined into one (GCC's note on passing vectors
// wider than the target's registers by value does not apply).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
/// The crossings that the exact method finds for one iso-value in the cells of `mask` in
/// `block` along each ray r of `rays`: `visit(r, cell, tIn, tOut, s)` for each cell that r
/// passes (the cells, intervals and order walkMaskedCells gives r for its interval [t0[r],
/// t1[r]] in the part) where intersectExact, on CellTester's interval (r's [tIn, tOut] in the
/// cell clipped to its [tMin, tMax] in the packet), finds the first root s (in [0, 1]), each
/// value to the last bit. The cells passed are counted in `counters` as CellTester counts them.
/// `visit` may clear bits of `rays`: those rays see no more cells.
///
/// The cells of one step (LeafCells.h) are tested a cell and a group of rays at a time; the
/// rays that the cells' step 0 does not reject are then solved together, several in the lanes
/// (firstRootsOfCubicsIn), and visited in turn. Each ray passes at most one cell of a step, so
/// each still gets its cells in its order.
/// The packet's rays must share the origin of `block` (the packet traversal's condition).
/// L: the lanes (Lanes.h); walkBlockCells picks them for the CPU.
template<class L, class T, class Visit>
__attribute__((always_inline)) inline void walkBlockCellsIn(const TypedVolume<T>& volume, const BlockPart& block,
  std::uint64_t mask, const PacketBounds& bounds, const PacketRays& packet, const double* t0, const double* t1,
  std::uint64_t& rays, double iso, TraversalCounters& counters, Visit&& visit)
{
  using Lanes = typename L::Values;
  using LaneMask = typename L::Mask;
  static_assert(MaxPacketRays % L::count == 0, "a packet's rays fill whole groups of lanes");
  int octant = 0, nearOffset[3];
  for (int a = 0; a < 3; ++a)
  {
    const bool down = !bounds.positive[a];
    octant |= down ? 1 << a : 0;
    nearOffset[a] = down ? 1 : 0;
  }
  // Per axis and local coordinate c, the rays whose slab of c meets their interval [t0, t1]
  // (walkMaskedCells' rows): a cell's rays are those in all three of its slabs' sets. Taken for
  // all the block's planes and slabs, not only the part's: fixed trip counts, unrolled into
  // registers, without the mispredicted loop ends of the part's 1-4 slabs (~5% of a frame);
  // the sets of slabs outside the part are never read (`mask` holds only the part's cells).
  std::uint64_t inSlab[3][BlockSide] = {};
  for (std::uint64_t groups = groupsOf<L>(rays); groups; groups &= groups - 1)
  {
    const int r = __builtin_ctzll(groups);
    const Lanes lo = lanesAt<L>(&t0[r]), hi = lanesAt<L>(&t1[r]);
    for (int a = 0; a < 3; ++a)
    {
      const Lanes inverse = lanesAt<L>(&packet.inverse[a][r]);
      Lanes planes[BlockSide + 1];
      for (int p = 0; p <= BlockSide; ++p)
      {
        planes[p] = block.offsets[a][p] * inverse;
      }
      // The slab's entry and exit: its near and far plane's products (c + nearOffset and
      // c + 1 - nearOffset), with fixed indices on either side of the axis' one sign.
      const auto meetSlabs = [&](auto up)
      {
        for (int c = 0; c < BlockSide; ++c)
        {
          const Lanes entry = up ? planes[c] : planes[c + 1], exit = up ? planes[c + 1] : planes[c];
          const LaneMask meets = (exit >= lo) & (entry <= hi);
          inSlab[a][c] |= raysOf<L>(meets, r);
        }
      };
      if (nearOffset[a] == 0)
      {
        meetSlabs(std::true_type{});
      }
      else
      {
        meetSlabs(std::false_type{});
      }
    }
  }
  const Lanes isoLanes = Lanes{} + iso;
  // A step's rays left for the root finding: their cubics, cells and intervals, in turn.
  // (At most one per ray, and room for a whole group of lanes written past the last.)
  constexpr int Room = MaxPacketRays + L::count;
  struct Candidates
  {
    alignas(32) double A[Room], B[Room], C[Room], D[Room], zero[Room], tIn[Room], tOut[Room], s[Room];
    int ray[Room], cell[Room];
  } candidates;
  for (const std::uint64_t step : blockOrder.steps[octant])
  {
    if (!mask || !rays)
    {
      return;
    }
    int waiting = 0;
    std::uint64_t cells = mask & step;
    mask &= ~step;
    for (; cells && rays; cells &= cells - 1)
    {
      const int bit = __builtin_ctzll(cells);
      const int local[3] = { bit & 3, (bit >> 2) & 3, bit >> 4 };
      const std::uint64_t passing = rays & inSlab[0][local[0]] & inSlab[1][local[1]] & inSlab[2][local[2]];
      if (!passing)
      {
        continue;
      }
      CellIndex cell;
      double in[3], out[3];
      for (int a = 0; a < 3; ++a)
      {
        cell[a] = block.origin[a] + local[a];
        in[a] = block.offsets[a][local[a] + nearOffset[a]];
        out[a] = block.offsets[a][local[a] + 1 - nearOffset[a]];
      }
      double corners[8];
      Lanes cornerLanes[8], zero;
      bool loaded = false;
      // The groups of rays holding one in the cell's slabs.
      for (std::uint64_t groups = groupsOf<L>(passing); groups; groups &= groups - 1)
      {
        const int r = __builtin_ctzll(groups);
        Lanes inT[3], outT[3];
        for (int a = 0; a < 3; ++a)
        {
          const Lanes inverse = lanesAt<L>(&packet.inverse[a][r]);
          inT[a] = in[a] * inverse;
          outT[a] = out[a] * inverse;
        }
        const Lanes inXY = inT[0] > inT[1] ? inT[0] : inT[1], tIn = inXY > inT[2] ? inXY : inT[2];
        const Lanes outXY = outT[0] < outT[1] ? outT[0] : outT[1], tOut = outXY < outT[2] ? outXY : outT[2];
        const LaneMask passed = lanesOf<L>(passing, r) & (tOut > tIn);
        const std::uint64_t passedRays = raysOf<L>(passed, r);
        if (!passedRays)
        {
          continue;
        }
        if (!loaded)
        {
          volume.loadCorners(cell[0], cell[1], cell[2], corners);
          for (int k = 0; k < 8; ++k)
          {
            cornerLanes[k] = Lanes{} + corners[k];
          }
          zero = Lanes{} + roundingZero(corners, iso);
          loaded = true;
        }
        // As CellTester: the interval clipped to the ray's, the entry point a and the chord b.
        const Lanes tMin = lanesAt<L>(&packet.tMin[r]), tMax = lanesAt<L>(&packet.tMax[r]);
        const Lanes from = tIn > tMin ? tIn : tMin, to = tOut < tMax ? tOut : tMax;
        Lanes a[3], b[3];
        for (int axis = 0; axis < 3; ++axis)
        {
          const Lanes direction = lanesAt<L>(&packet.direction[axis][r]);
          a[axis] = bounds.origin[axis] + from * direction - double(cell[axis]);
          b[axis] = bounds.origin[axis] + to * direction - double(cell[axis]) - a[axis];
        }
        Lanes A, B, C, D;
        cubicCoefficients(cornerLanes, a, b, isoLanes, A, B, C, D);
        // CellTester's counts: a visit and its corners for each cell passed, an intersect call
        // where the clipped interval is not empty.
        const LaneMask reached = passed & (from <= to);
        const int passedCount = __builtin_popcountll(passedRays);
        counters.cellsVisited += passedCount;
        counters.volumeAccesses += 8 * passedCount;
        counters.intersectCalls += __builtin_popcountll(raysOf<L>(reached, r));
        // The rays step 0 does not reject join the step's candidates (without a branch per ray).
        const unsigned kept = unsigned(raysOf<L>(reached & ~staysOnOneSide(A, B, C, D, zero), 0));
        storeKept<L>(&candidates.A[waiting], A, kept);
        storeKept<L>(&candidates.B[waiting], B, kept);
        storeKept<L>(&candidates.C[waiting], C, kept);
        storeKept<L>(&candidates.D[waiting], D, kept);
        storeKept<L>(&candidates.tIn[waiting], tIn, kept);
        storeKept<L>(&candidates.tOut[waiting], tOut, kept);
        std::memcpy(&candidates.zero[waiting], &zero, sizeof zero); // the cell's, in every lane
        storeKeptLanes<L>(&candidates.ray[waiting], r, kept);
        const typename L::Ints cellLanes = typename L::Ints{} + bit;
        std::memcpy(&candidates.cell[waiting], &cellLanes, sizeof cellLanes);
        waiting += __builtin_popcount(kept);
      }
    }
    if (!waiting)
    {
      continue;
    }
    // The step's roots, L::count at a time (the lanes past the last candidate repeat it).
    for (int n = waiting; n < waiting + L::count - 1; ++n)
    {
      candidates.A[n] = candidates.A[waiting - 1];
      candidates.B[n] = candidates.B[waiting - 1];
      candidates.C[n] = candidates.C[waiting - 1];
      candidates.D[n] = candidates.D[waiting - 1];
      candidates.zero[n] = candidates.zero[waiting - 1];
    }
    for (int n = 0; n < waiting; n += L::count)
    {
      const Lanes roots = firstRootsOfCubicsIn<L>(lanesAt<L>(&candidates.A[n]), lanesAt<L>(&candidates.B[n]),
        lanesAt<L>(&candidates.C[n]), lanesAt<L>(&candidates.D[n]), lanesAt<L>(&candidates.zero[n]),
        (laneIndices<L>() + n) < waiting);
      std::memcpy(&candidates.s[n], &roots, sizeof roots);
    }
    for (int n = 0; n < waiting; ++n)
    {
      if (candidates.s[n] >= 0.0)
      {
        const int bit = candidates.cell[n];
        const CellIndex cell{ block.origin[0] + (bit & 3), block.origin[1] + ((bit >> 2) & 3),
          block.origin[2] + (bit >> 4) };
        visit(candidates.ray[n], cell, candidates.tIn[n], candidates.tOut[n], candidates.s[n]);
      }
    }
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
/// The same compiled for AVX2 (chosen at run time), four rays a lane group.
template<class T, class Visit>
__attribute__((target("avx2"))) void walkBlockCellsAvx2(const TypedVolume<T>& volume, const BlockPart& block,
  std::uint64_t mask, const PacketBounds& bounds, const PacketRays& packet, const double* t0, const double* t1,
  std::uint64_t& rays, double iso, TraversalCounters& counters, Visit&& visit)
{
  walkBlockCellsIn<Lanes4Avx>(volume, block, mask, bounds, packet, t0, t1, rays, iso, counters, visit);
}

#endif

/// walkBlockCellsIn with the widest lanes the CPU runs: Lanes4 with AVX2, else Lanes2; the same
/// values either way.
template<class T, class Visit>
void walkBlockCells(const TypedVolume<T>& volume, const BlockPart& block, std::uint64_t mask,
  const PacketBounds& bounds, const PacketRays& packet, const double* t0, const double* t1, std::uint64_t& rays,
  double iso, TraversalCounters& counters, Visit&& visit)
{
#if defined(__x86_64__) && defined(__GNUC__)
  if (hasAvx2())
  {
    walkBlockCellsAvx2(volume, block, mask, bounds, packet, t0, t1, rays, iso, counters, visit);
    return;
  }
#endif
  walkBlockCellsIn<Lanes2>(volume, block, mask, bounds, packet, t0, t1, rays, iso, counters, visit);
}
#pragma GCC diagnostic pop
} // namespace isokd::detail
