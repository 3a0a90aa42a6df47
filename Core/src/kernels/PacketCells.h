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

#include "kernels/KernelIsa.h"

#include "kernels/CellIntersection.h"
#include "kernels/CubicRootsInLanes.h"
#include "kernels/Lanes.h"
#include "kernels/LeafCells.h"
#include "kernels/PacketBounds.h"

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace isokd::detail
{
inline namespace ISOKD_KERNEL_ISA
{
// The lane types are used only inside functions inlined into one (GCC's note on passing vectors
// wider than the target's registers by value does not apply).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
/// A packet in one block part, as the lane walk takes it: the part, the packet's bounds and
/// rays (which share the part's ray origin, the packet traversal's condition), each ray r's
/// interval [t0[r], t1[r]] in the part, and the iso-value sought.
struct PacketInBlock
{
  const BlockPart& block;
  const PacketBounds& bounds;
  const PacketRays& packet;
  const double* t0;
  const double* t1;
  double iso;
};

/// The crossings that the exact method finds for `in.iso` in the cells of `cells` (a cell mask
/// of the block) along each ray r of `rays`: `visit(r, cell, tIn, tOut, s)` for each cell that
/// r passes (the cells, intervals and order walkMaskedCells gives r for its interval [t0[r],
/// t1[r]] in the part) where intersectExact, on CellTester's interval (r's [tIn, tOut] in the
/// cell clipped to its [tMin, tMax] in the packet), finds the first root s (in [0, 1]), each
/// value to the last bit. The cells passed are counted in `counters` as CellTester counts them.
/// `visit` may clear bits of `rays`: those rays see no more cells.
///
/// A ray goes on behind a crossing in the same walk (a translucent surface): `visit` returns
/// true when it has moved t0[r] (and its tMin) behind the crossing, as walkMaskedCells would be
/// started again on [t0[r], t1[r]]. The ray's slabs are then narrowed to its new interval, and
/// where the crossing's cell is still among them that cell is tested once more from the new
/// tMin (a second root in it), with the step's other such rays in the lanes (their corners
/// gathered), any root visited in turn. The ray then takes the later steps' cells in the lanes
/// with the others: the cells and intervals walkMaskedCells gives it from its new t0.
///
/// The cells of one step (LeafCells.h) are tested a cell and a group of rays at a time; the
/// rays that the cells' step 0 does not reject are then solved together, several in the lanes
/// (firstRootsOfCubicsIn), and visited in turn. Each ray passes at most one cell of a step, so
/// each still gets its cells in its order. L: the lanes (Lanes.h); walkBlockCells picks them
/// for the CPU.
template<class L, class T>
class LaneCellWalk
{
public:
  using Values = typename L::Values;
  using LaneMask = typename L::LaneMask;
  static_assert(MaxPacketRays % L::count == 0, "a packet's rays fill whole groups of lanes");

  __attribute__((always_inline))
  LaneCellWalk(const TypedVolume<T>& volume, const PacketInBlock& in, TraversalCounters& counters)
    : volume_(volume)
    , in_(in)
    , counters_(counters)
    , octant_(in.bounds.octant())
    , nearOffset_{ octant_ & 1, octant_ >> 1 & 1, octant_ >> 2 & 1 } // 1: the rays go down the axis
    , isoLanes_(Values{} + in.iso)
  {
  }

  template<class Visit>
  __attribute__((always_inline)) void run(std::uint64_t cells, std::uint64_t& rays, Visit&& visit)
  {
    findSlabRays(rays);
    for (const std::uint64_t step : blockOrder.steps[octant_])
    {
      if (!cells || !rays)
      {
        return;
      }
      int waiting = 0;
      std::uint64_t stepCells = cells & step;
      cells &= ~step;
      for (; stepCells && rays; stepCells &= stepCells - 1)
      {
        addCandidatesOfCell(__builtin_ctzll(stepCells), rays, waiting);
      }
      // The step's candidates, then the cells of those that went on behind a crossing, again.
      for (; waiting; waiting = addRetestedCandidates())
      {
        solveCandidates(waiting);
        visitCandidates(waiting, visit);
      }
    }
  }

private:
  /// Per axis and local coordinate c, the rays whose slab of c meets their interval [t0, t1]
  /// (walkMaskedCells' rows): a cell's rays are those in all three of its slabs' sets. Taken for
  /// all the block's planes and slabs, not only the part's: fixed trip counts, unrolled into
  /// registers, without the mispredicted loop ends of the part's 1-4 slabs; the sets of slabs
  /// outside the part are never read (the cell mask holds only the part's cells).
  __attribute__((always_inline)) void findSlabRays(std::uint64_t rays)
  {
    for (std::uint64_t groups = groupsOf<L>(rays); groups; groups &= groups - 1)
    {
      const int r = __builtin_ctzll(groups);
      const Values lo = lanesAt<L>(&in_.t0[r]), hi = lanesAt<L>(&in_.t1[r]);
      for (int a = 0; a < 3; ++a)
      {
        const Values inverse = lanesAt<L>(&in_.packet.inverse[a][r]);
        Values planes[BlockSide + 1];
        for (int p = 0; p <= BlockSide; ++p)
        {
          planes[p] = in_.block.offsets[a][p] * inverse;
        }
        // The slab's entry and exit: its near and far plane's products (c + nearOffset and
        // c + 1 - nearOffset), with fixed indices on either side of the axis' one sign.
        const auto meetSlabs = [&](auto up)
        {
          for (int c = 0; c < BlockSide; ++c)
          {
            const Values entry = up ? planes[c] : planes[c + 1], exit = up ? planes[c + 1] : planes[c];
            const LaneMask meets = (exit >= lo) & (entry <= hi);
            inSlab_[a][c] |= raysOf<L>(meets, r);
          }
        };
        if (nearOffset_[a] == 0)
        {
          meetSlabs(std::true_type{});
        }
        else
        {
          meetSlabs(std::false_type{});
        }
      }
    }
  }

  /// The cell `bit` of the block for the rays of `rays` in its three slabs: counted as
  /// CellTester counts, and those whose cubic step 0 does not reject added to the candidates.
  __attribute__((always_inline)) void addCandidatesOfCell(int bit, std::uint64_t rays, int& waiting)
  {
    const CellIndex local = localCell(bit);
    const std::uint64_t passing = rays & inSlab_[0][local[0]] & inSlab_[1][local[1]] & inSlab_[2][local[2]];
    if (!passing)
    {
      return;
    }
    CellIndex cell;
    double in[3], out[3];
    for (int a = 0; a < 3; ++a)
    {
      cell[a] = in_.block.origin[a] + local[a];
      in[a] = in_.block.offsets[a][local[a] + nearOffset_[a]];
      out[a] = in_.block.offsets[a][local[a] + 1 - nearOffset_[a]];
    }
    double* corners = cellCorners_[bit];
    Values cornerLanes[8], zero;
    bool loaded = false;
    // The groups of rays holding one in the cell's slabs.
    for (std::uint64_t groups = groupsOf<L>(passing); groups; groups &= groups - 1)
    {
      const int r = __builtin_ctzll(groups);
      Values inT[3], outT[3];
      for (int a = 0; a < 3; ++a)
      {
        const Values inverse = lanesAt<L>(&in_.packet.inverse[a][r]);
        inT[a] = in[a] * inverse;
        outT[a] = out[a] * inverse;
      }
      const Values inXY = inT[0] > inT[1] ? inT[0] : inT[1], tIn = inXY > inT[2] ? inXY : inT[2];
      const Values outXY = outT[0] < outT[1] ? outT[0] : outT[1], tOut = outXY < outT[2] ? outXY : outT[2];
      const LaneMask passed = lanesOf<L>(passing, r) & (tOut > tIn);
      if (!raysOf<L>(passed, r))
      {
        continue;
      }
      if (!loaded)
      {
        volume_.loadCorners(cell[0], cell[1], cell[2], corners);
        for (int k = 0; k < 8; ++k)
        {
          cornerLanes[k] = Values{} + corners[k];
        }
        cellZero_[bit] = roundingZero(corners, in_.iso);
        zero = Values{} + cellZero_[bit];
        loaded = true;
      }
      addCandidates(r, bit, cell, cornerLanes, zero, tIn, tOut, passed, waiting);
    }
  }

  /// The cubics of rays r .. r + L::count in the cell `bit` (`cell`, with corners `cornerLanes`
  /// and rounding zero `zero`) on [tIn, tOut], for the lanes of `passed`: counted, and those
  /// step 0 does not reject kept as candidates (without a branch per ray).
  __attribute__((always_inline)) void addCandidates(int r, int bit, const CellIndex& cell, const Values cornerLanes[8],
    Values zero, Values tIn, Values tOut, LaneMask passed, int& waiting)
  {
    const PacketRays& packet = in_.packet;
    Values direction[3], cellLanes[3];
    for (int axis = 0; axis < 3; ++axis)
    {
      direction[axis] = lanesAt<L>(&packet.direction[axis][r]);
      cellLanes[axis] = Values{} + double(cell[axis]);
    }
    const unsigned kept = keepCandidates(cornerLanes, zero, tIn, tOut, lanesAt<L>(&packet.tMin[r]),
      lanesAt<L>(&packet.tMax[r]), direction, cellLanes, passed, waiting);
    Candidates& c = candidates_;
    std::memcpy(&c.zero[waiting], &zero, sizeof zero); // the cell's, in every lane
    storeKeptLanes<L>(&c.ray[waiting], r, kept);
    const typename L::Ints bits = typename L::Ints{} + bit;
    std::memcpy(&c.cell[waiting], &bits, sizeof bits);
    waiting += __builtin_popcount(kept);
  }

  /// The cells of the rays that went on behind a crossing in them (retests_), tested again from
  /// the rays' new tMin, L::count at a time (the lanes past the last repeat it): the candidates
  /// kept, as addCandidates keeps them. Returns how many.
  __attribute__((always_inline)) int addRetestedCandidates()
  {
    const int count = retestCount_;
    retestCount_ = 0;
    int waiting = 0;
    const PacketRays& packet = in_.packet;
    for (int i = 0; i < count; i += L::count)
    {
      const auto of = [&](int lane) -> const Retest& { return retests_[std::min(i + lane, count - 1)]; };
      Values corners[8], direction[3], cellLanes[3];
      for (int k = 0; k < 8; ++k)
      {
        corners[k] = lanesFrom<L>([&](int lane) { return cellCorners_[of(lane).cell][k]; });
      }
      for (int axis = 0; axis < 3; ++axis)
      {
        direction[axis] = lanesFrom<L>([&](int lane) { return packet.direction[axis][of(lane).ray]; });
        cellLanes[axis] =
          lanesFrom<L>([&](int lane) { return double(in_.block.origin[axis] + localCell(of(lane).cell)[axis]); });
      }
      const Values zero = lanesFrom<L>([&](int lane) { return cellZero_[of(lane).cell]; });
      const unsigned kept = keepCandidates(corners, zero, lanesFrom<L>([&](int lane) { return of(lane).tIn; }),
        lanesFrom<L>([&](int lane) { return of(lane).tOut; }),
        lanesFrom<L>([&](int lane) { return packet.tMin[of(lane).ray]; }),
        lanesFrom<L>([&](int lane) { return packet.tMax[of(lane).ray]; }), direction, cellLanes,
        (laneIndices<L>() + i) < count, waiting);
      Candidates& c = candidates_;
      storeKept<L>(&c.zero[waiting], zero, kept);
      for (unsigned m = kept, n = waiting; m; m &= m - 1, ++n)
      {
        c.ray[n] = of(__builtin_ctz(m)).ray;
        c.cell[n] = of(__builtin_ctz(m)).cell;
      }
      waiting += __builtin_popcount(kept);
    }
    return waiting;
  }

  /// CellTester for the lanes of `passed` in cells of corners `cornerLanes` (origins
  /// `cellLanes`, rounding zeros `zero`), on [tIn, tOut] clipped to the rays' [tMin, tMax], along
  /// directions `direction`: counted as CellTester counts; the cubics that step 0 does not
  /// reject stored from candidates_[waiting] on with their intervals (A, B, C, D, tIn, tOut).
  /// Returns their lanes.
  __attribute__((always_inline)) unsigned keepCandidates(const Values cornerLanes[8], Values zero, Values tIn,
    Values tOut, Values tMin, Values tMax, const Values direction[3], const Values cellLanes[3], LaneMask passed,
    int waiting)
  {
    // As CellTester: the interval clipped to the ray's, the entry point a and the chord b.
    const Values from = tIn > tMin ? tIn : tMin, to = tOut < tMax ? tOut : tMax;
    Values a[3], b[3];
    for (int axis = 0; axis < 3; ++axis)
    {
      a[axis] = in_.bounds.origin[axis] + from * direction[axis] - cellLanes[axis];
      b[axis] = in_.bounds.origin[axis] + to * direction[axis] - cellLanes[axis] - a[axis];
    }
    Values A, B, C, D;
    cubicCoefficients(cornerLanes, a, b, isoLanes_, A, B, C, D);
    // CellTester's counts: a visit and its corners for each cell passed, an intersect call
    // where the clipped interval is not empty.
    const LaneMask reached = passed & (from <= to);
    const int passedCount = __builtin_popcountll(raysOf<L>(passed, 0));
    counters_.cellsVisited += passedCount;
    counters_.volumeAccesses += 8 * passedCount;
    counters_.intersectCalls += __builtin_popcountll(raysOf<L>(reached, 0));
    const unsigned kept = unsigned(raysOf<L>(reached & ~staysOnOneSide(A, B, C, D, zero), 0));
    Candidates& c = candidates_;
    storeKept<L>(&c.A[waiting], A, kept);
    storeKept<L>(&c.B[waiting], B, kept);
    storeKept<L>(&c.C[waiting], C, kept);
    storeKept<L>(&c.D[waiting], D, kept);
    storeKept<L>(&c.tIn[waiting], tIn, kept);
    storeKept<L>(&c.tOut[waiting], tOut, kept);
    return kept;
  }

  /// The first roots of the step's `waiting` candidates, L::count at a time (the lanes past the
  /// last candidate repeat it).
  __attribute__((always_inline)) void solveCandidates(int waiting)
  {
    Candidates& c = candidates_;
    for (int n = waiting; n < waiting + L::count - 1; ++n)
    {
      c.A[n] = c.A[waiting - 1];
      c.B[n] = c.B[waiting - 1];
      c.C[n] = c.C[waiting - 1];
      c.D[n] = c.D[waiting - 1];
      c.zero[n] = c.zero[waiting - 1];
    }
    for (int n = 0; n < waiting; n += L::count)
    {
      const Values roots = firstRootsOfCubicsIn<L>(lanesAt<L>(&c.A[n]), lanesAt<L>(&c.B[n]), lanesAt<L>(&c.C[n]),
        lanesAt<L>(&c.D[n]), lanesAt<L>(&c.zero[n]), (laneIndices<L>() + n) < waiting);
      std::memcpy(&c.s[n], &roots, sizeof roots);
    }
  }

  /// The candidates with a root, in turn; a ray that goes on behind its crossing, with that
  /// cell still among its narrowed slabs, is kept in retests_ (see the class comment).
  template<class Visit>
  __attribute__((always_inline)) void visitCandidates(int waiting, Visit& visit)
  {
    const Candidates& c = candidates_;
    for (int n = 0; n < waiting; ++n)
    {
      if (c.s[n] >= 0.0)
      {
        const CellIndex local = localCell(c.cell[n]);
        const CellIndex cell{ in_.block.origin[0] + local[0], in_.block.origin[1] + local[1],
          in_.block.origin[2] + local[2] };
        const int r = c.ray[n];
        if (visit(r, cell, c.tIn[n], c.tOut[n], c.s[n]))
        {
          narrowSlabs(r);
          if ((inSlab_[0][local[0]] & inSlab_[1][local[1]] & inSlab_[2][local[2]]) >> r & 1)
          {
            retests_[retestCount_++] = Retest{ r, c.cell[n], c.tIn[n], c.tOut[n] };
          }
        }
      }
    }
  }

  /// Ray r's slab sets for its interval [t0[r], t1[r]] after t0[r] moved on (only ever
  /// later, t1[r] as it was): the ray leaves the slabs whose exit now lies before t0[r], with
  /// findSlabRays' products and test (the slabs' entries are still before t1[r]).
  __attribute__((always_inline)) void narrowSlabs(int r)
  {
    using Four = Lanes4::Values; // a slab of each local coordinate in a lane
    const Four lo = Four{} + in_.t0[r];
    for (int a = 0; a < 3; ++a)
    {
      const Four exits = lanesAt<Lanes4>(&in_.block.offsets[a][1 - nearOffset_[a]]) * in_.packet.inverse[a][r];
      const std::uint64_t behind = raysOf<Lanes4>(~(exits >= lo), 0);
      for (int c = 0; c < BlockSide; ++c)
      {
        inSlab_[a][c] &= ~((behind >> c & 1) << r); // without a branch on the slab
      }
    }
  }

  const TypedVolume<T>& volume_;
  const PacketInBlock& in_;
  TraversalCounters& counters_;
  const int octant_;
  const int nearOffset_[3];
  const Values isoLanes_;
  std::uint64_t inSlab_[3][BlockSide] = {};
  /// The corners and rounding zero of each cell of the block loaded so far (by its bit).
  double cellCorners_[64][8], cellZero_[64];
  /// The rays whose cell is to be tested again behind their crossing (at most one per ray).
  struct Retest
  {
    int ray, cell; ///< cell: its bit
    double tIn, tOut;
  } retests_[MaxPacketRays];
  int retestCount_ = 0;
  /// A step's rays left for the root finding: their cubics, cells and intervals, in turn (at
  /// most one per ray, and room for a whole group of lanes written past the last).
  static constexpr int Room = MaxPacketRays + L::count;
  struct Candidates
  {
    alignas(32) double A[Room], B[Room], C[Room], D[Room], zero[Room], tIn[Room], tOut[Room], s[Room];
    int ray[Room], cell[Room];
  } candidates_;
};

template<class L, class T, class Visit>
__attribute__((always_inline)) inline void walkBlockCellsIn(const TypedVolume<T>& volume, const PacketInBlock& in,
  std::uint64_t cells, std::uint64_t& rays, TraversalCounters& counters, Visit&& visit)
{
  LaneCellWalk<L, T>(volume, in, counters).run(cells, rays, visit);
}

/// walkBlockCellsIn with the kernel's lanes (WideLanes: Lanes8, Lanes4 or Lanes2 by the file's
/// instruction set); the same values at any width.
template<class T, class Visit>
void walkBlockCells(const TypedVolume<T>& volume, const PacketInBlock& in, std::uint64_t cells, std::uint64_t& rays,
  TraversalCounters& counters, Visit&& visit)
{
  walkBlockCellsIn<WideLanes>(volume, in, cells, rays, counters, visit);
}
#pragma GCC diagnostic pop
} // namespace ISOKD_KERNEL_ISA
} // namespace isokd::detail
