// First hits of a packet of coherent rays (a block of pixels of a pinhole camera) through the
// min/max kD-tree, after the packet traversal of Wald et al., "Faster Isosurface Ray Tracing
// using Implicit KD-Trees" (TVCG 2005), with the packet culled against node boxes by interval
// arithmetic over its rays' reciprocal directions (as Boulos et al. 2007 do for frusta).
//
// The packet descends the tree once: a node is fetched, range-tested and box-tested once for
// all rays, with no per-ray state. At a leaf the packet takes the leaf's 4x4x4-cell blocks in
// its rays' order (LeafCells.h); each ray still waiting for its hit clips itself to a block's
// part of the leaf (the slab test of Ray.h) and visits the part's marked cells with the
// single-ray cell test; for the exact method and one iso-value the block's cells are taken
// for all those rays at once, in the lanes of a vector (PacketCells.h), with the same values.
// Without block masks each ray walks the leaf with the 3-D DDA. That gives each ray exactly the
// single-ray traversal's answer (FirstHit.h):
//  - it walks the same leaves: those holding an iso-value whose box its slab test accepts (the
//    interval arithmetic bounds every ray's own rounded slab values, so it never culls a box a
//    ray would enter);
//  - with the same [tNear, tFar]: the single-ray traversal narrows the interval at split planes
//    with the same products (plane - origin) * inverseDirection that the slab test takes at
//    the leaf's faces, and max/min of such monotone values pick the same faces;
//  - in the same order: children are visited from the side of the packet's common origin, the
//    near side of every ray that crosses the plane.
// That argument needs the packet's rays to share one origin lying on no integer plane (no
// split plane, no box face) and directions with no zero component and one sign per axis;
// other packets are traced ray by ray. Tests compare both paths bit for bit.
#pragma once

#include "isokd/FirstHit.h"
#include "isokd/LeafCells.h"
#include "isokd/PacketCells.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace isokd
{

/// The default of findFirstHits: every ray stops at its first hit.
struct StopAtFirstHit
{
  bool operator()(int, const Hit&, double&) const { return false; }
};

/// The first hits of `count` (<= MaxPacketRays) rays in index space, hits[r] exactly as
/// findFirstHit(rays[r]) gives it, the counters included except rayBoxTests, which counts
/// the packet's node tests plus the rays' leaf tests (the work actually done).
///
/// Every crossing found is passed to `goOn(r, hit, tMin)`, front to back along ray r; when it
/// returns true (a translucent surface) ray r goes on from the `tMin` it sets, as if traced
/// again from there: the same crossings and intersect calls as a restart, without descending
/// the tree again (the packet's leaves come in each ray's order, so what lies behind a
/// crossing is in its leaf or in the leaves still to come).
template<class T, class GoOn = StopAtFirstHit>
void findFirstHits(const TypedVolume<T>& volume, const CellBox& cells, const IndexRay* rays, int count,
  const HitQuery& query, TraversalCounters& counters, Hit* hits, GoOn&& goOn = {})
{
  using Mask = std::uint64_t;
  static_assert(MaxPacketRays <= 64, "one bit per ray");
  detail::PacketBounds bounds;
  if (query.acceleration != Acceleration::KdTree || count < 2 || query.isoCount <= 0 ||
    !detail::packetBounds(rays, count, bounds))
  {
    for (int r = 0; r < count; ++r)
    {
      hits[r] = findFirstHit(volume, cells, rays[r], query, counters);
      IndexRay onward = rays[r];
      for (Hit hit = hits[r]; hit.found && goOn(r, hit, onward.tMin) && onward.tMin <= onward.tMax;)
      {
        hit = findFirstHit(volume, cells, onward, query, counters);
      }
    }
    return;
  }
  for (int r = 0; r < count; ++r)
  {
    hits[r] = Hit{};
  }
  const KdTree& tree = *query.tree;
  const KdNode* nodes = tree.nodes().data();
  detail::PacketSlabs slabs(rays, count);
  CellBlockMasks* const masks = query.blockMasks.get();
  // The rays as traced now: a ray that goes on behind a crossing gets a copy with a later tMin.
  const IndexRay* current[MaxPacketRays];
  IndexRay onward[MaxPacketRays];
  // The exact method with one iso-value takes a block's cells for all rays at once (PacketCells.h).
  const bool inLanes = query.method == IntersectionMethod::Exact && query.isoCount == 1;
  for (int r = 0; r < count; ++r)
  {
    current[r] = &rays[r];
  }
  struct Entry
  {
    CellBox box;
    std::uint32_t node;
  };
  detail::TraversalStack<Entry, 64> stack;
  Entry e{ tree.rootBox(), 0u };
  Mask waiting = count == 64 ? ~Mask(0) : (Mask(1) << count) - 1; // rays still going
  const int octant = (bounds.positive[0] ? 0 : 1) | (bounds.positive[1] ? 0 : 2) | (bounds.positive[2] ? 0 : 4);
  for (;;)
  {
    const KdNode& node = nodes[e.node];
    ++counters.rayBoxTests;
    if (node.holdsAny(query.levels.data(), query.isoCount) && bounds.mayHit(e.box))
    {
      if (!node.isLeaf())
      {
        // Near child first: the side of the shared origin (which lies on no split plane).
        const int axis = node.axis();
        const int plane = node.split();
        const bool lowFirst = bounds.origin[axis] < plane;
        Entry& far = stack.push();
        far.box = e.box;
        (lowFirst ? far.box.lo : far.box.hi)[axis] = plane;
        far.node = lowFirst ? tree.rightChild(e.node) : e.node + 1;
        (lowFirst ? e.box.hi : e.box.lo)[axis] = plane;
        e.node = lowFirst ? e.node + 1 : tree.rightChild(e.node);
        continue;
      }
      // A crossing of ray r found in a box (r's interval clipped to it: [tNear, tFar]):
      // recorded, and when the ray goes on behind it, true with tNear moved behind it.
      auto goesOnInBox = [&](int r, const IndexRay& ray, const Hit& hit, double& tNear, double tFar)
      {
        if (!hits[r].found)
        {
          hits[r] = hit;
        }
        onward[r] = ray;
        if (!goOn(r, hit, onward[r].tMin) || !(onward[r].tMin <= onward[r].tMax))
        {
          waiting &= ~(Mask(1) << r);
          return false;
        }
        // On behind the crossing: this box from the new tMin, then the boxes to come.
        current[r] = &onward[r];
        slabs.tMin[r] = onward[r].tMin;
        tNear = std::max(tNear, onward[r].tMin);
        return tNear <= tFar;
      };
      // Ray r walks [tNear, tFar] of a box with `walk(ray, t0, t1, hit)`, again from behind each
      // translucent crossing.
      auto walkOn = [&](int r, double tNear, double tFar, auto&& walk)
      {
        for (;;)
        {
          const IndexRay& ray = *current[r];
          Hit hit;
          if (!walk(ray, tNear, tFar, hit) || !goesOnInBox(r, ray, hit, tNear, tFar))
          {
            return;
          }
        }
      };
      alignas(16) double tNear[MaxPacketRays], tFar[MaxPacketRays];
      if (masks)
      {
        // With cell masks: the leaf's blocks in the rays' order, as small leaves of their own,
        // where the rays visit only the marked cells.
        forEachBlock(e.box, octant,
          [&](const CellIndex& block, const CellBox& part)
          {
            const CellIndex origin{ BlockSide * block[0], BlockSide * block[1], BlockSide * block[2] };
            const std::uint64_t mask =
              masks->get(block[0], block[1], block[2], volume, query) & blockCells(origin, part);
            ++counters.rayBoxTests;
            if (!mask)
            {
              return false;
            }
            // Only the box of the marked cells can give a hit: rays that miss it are not walked.
            const CellBox marked = markedBox(origin, mask);
            if (!bounds.mayHit(marked))
            {
              return false;
            }
            const BlockPart cellsPart(origin, marked, bounds.origin); // the packet's rays share their origin
            auto walk = [&](const IndexRay& ray, double t0, double t1, Hit& hit)
            {
              return walkMaskedCells(
                ray, cellsPart, t0, t1, mask, detail::CellTester<T, true>{ volume, ray, query, counters, hit });
            };
            counters.rayBoxTests += __builtin_popcountll(waiting);
            Mask entering = waiting & slabs.clip(bounds, marked, tNear, tFar);
            if (!inLanes)
            {
              for (; entering; entering &= entering - 1)
              {
                const int r = __builtin_ctzll(entering);
                walkOn(r, tNear[r], tFar[r], walk);
              }
              return !waiting;
            }
            detail::walkBlockCells(volume, cellsPart, mask, bounds, slabs, tNear, tFar, entering, query.isoValues[0],
              [&](int r, const CellIndex& cell, const double* corners, double tIn, double tOut, bool rejected,
                const CubicAlongRay& cubic)
              {
                const IndexRay& ray = *current[r];
                Hit hit;
                const detail::CellTester<T, true> test{ volume, ray, query, counters, hit };
                if (rejected)
                {
                  test.countRejected();
                  return;
                }
                if (!test.visitLoaded(cell, corners, tIn, tOut, cubic))
                {
                  return;
                }
                entering &= ~(Mask(1) << r); // its walk of the block ends at the crossing ...
                if (goesOnInBox(r, ray, hit, tNear[r], tFar[r]))
                {
                  walkOn(r, tNear[r], tFar[r], walk); // ... or goes on behind it, cell by cell
                }
              });
            return !waiting;
          });
      }
      else
      {
        counters.rayBoxTests += __builtin_popcountll(waiting);
        for (Mask m = waiting & slabs.clip(bounds, e.box, tNear, tFar); m; m &= m - 1)
        {
          const int r = __builtin_ctzll(m);
          walkOn(r, tNear[r], tFar[r],
            [&](const IndexRay& ray, double t0, double t1, Hit& hit) {
              return walkCells(ray, e.box, t0, t1, detail::CellTester<T>{ volume, ray, query, counters, hit });
            });
        }
      }
      if (!waiting)
      {
        return;
      }
    }
    if (stack.empty())
    {
      return;
    }
    e = stack.pop();
  }
}

} // namespace isokd
