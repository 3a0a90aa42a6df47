// First hits of a packet of coherent rays (a block of pixels of a pinhole camera) through the
// min/max kD-tree, after the packet traversal of Wald et al., "Faster Isosurface Ray Tracing
// using Implicit KD-Trees" (TVCG 2005), with the packet culled against node boxes by interval
// arithmetic over its rays' reciprocal directions (as Boulos et al. 2007 do for frusta).
//
// The packet descends the tree once: a node is fetched, range-tested and box-tested once for
// all rays, with no per-ray state; neighbouring packets (4x4 blocks of a frame) descend it
// together, each node tested once for all of them (findFirstHitsOfGroup, PacketGroup.h). A leaf's blocks that
// hold marked cells are found once for all packets meeting it (MarkedLeaf), and the box of
// them all is tested with the group's bounds, then with each packet's. At a leaf the packet
// takes those blocks in its rays' order (LeafCells.h); each ray still waiting
// for its hit clips itself to a block's part of the leaf (the slab test of Ray.h) and visits
// the part's marked cells with the single-ray cell test; for the exact method and one
// iso-value the block's cells are taken for all those rays at once, in the lanes of a vector
// (PacketCells.h), with the same values. Without block masks each ray walks the leaf with the
// 3-D DDA. That gives each ray exactly the single-ray traversal's answer (FirstHit.h):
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

#include "kernels/KernelIsa.h"

#include "kernels/Crossings.h"
#include "kernels/FirstHit.h"
#include "kernels/LeafCells.h"
#include "kernels/PacketCells.h"
#include "kernels/TreeDescent.h"

#include <algorithm>
#include <cstdint>
#include <new>
#include <optional>
#include <type_traits>
#include <vector>

namespace isokd
{
namespace detail
{
inline namespace ISOKD_KERNEL_ISA
{
/// One packet's descent of the tree (findFirstHits, for a packet that qualifies).
template<class T, class GoOn>
class PacketTracer
{
public:
  PacketTracer(const TypedVolume<T>& volume, PacketRays& rays, const HitQuery& query, const PacketBounds& bounds,
    TraversalCounters& counters, Hit* hits, GoOn& goOn)
    : volume_(volume)
    , query_(query)
    , bounds_(bounds)
    , counters_(counters)
    , hits_(hits)
    , goOn_(goOn)
    , rays_(rays)
    , masks_(query.blockMasks)
    , inLanes_(query.method == IntersectionMethod::Exact && query.isoCount == 1)
    , octant_(bounds.octant())
    , waiting_(rays.count == 64 ? ~RaySet(0) : (RaySet(1) << rays.count) - 1)
  {
  }

  /// Front to back through the tree until every ray is done; returns the rays that hit (bit r:
  /// ray r), whose hits are written (the others' entries are left as they were).
  std::uint64_t descendAll()
  {
    descend();
    return finish();
  }

  /// A leaf reached by the descent of a group of packets (findFirstHitsOfGroup), `planes` as
  /// this packet meets it (the group's packets share origin and signs), with cell masks its
  /// `marked` blocks (found for the group's octant): traced where this packet's own test does
  /// not cull it. True when the packet is done.
  bool visitLeaf(const CellBox& leaf, const PacketBox& planes, const MarkedLeaf* marked)
  {
    if (!waiting_)
    {
      return true;
    }
    if (marked)
    {
      traceMarkedLeaf(*marked);
      return !waiting_;
    }
    ++counters_.rayBoxTests;
    if (bounds_.mayHit(planes))
    {
      traceLeaf(leaf);
    }
    return !waiting_;
  }

  /// The rays that hit, once the descent is over.
  std::uint64_t finish() const { return found_; }

private:
  using RaySet = std::uint64_t; ///< bit r: ray r of the packet

  void descend()
  {
    descendTree(query_, bounds_, counters_,
      [this](const CellBox& leaf, const PacketBox&)
      {
        traceLeaf(leaf);
        return !waiting_;
      });
  }

  /// The rays still going through a leaf: with cell masks its marked blocks in the rays' order,
  /// as small leaves of their own where the rays visit only the marked cells; else the 3-D DDA.
  void traceLeaf(const CellBox& leaf)
  {
    if (masks_)
    {
      if (!ownLeaf_)
      {
        ownLeaf_.emplace();
      }
      if (ownLeaf_->find(leaf, octant_, *masks_, volume_, query_))
      {
        traceMarkedLeaf(*ownLeaf_);
      }
      return;
    }
    counters_.rayBoxTests += __builtin_popcountll(waiting_);
    for (RaySet m = rays_.clip(bounds_, leaf, waiting_, tNear_, tFar_); m; m &= m - 1)
    {
      const int r = __builtin_ctzll(m);
      walkOn(r, tNear_[r], tFar_[r],
        [&](const IndexRay& ray, double t0, double t1, Hit& hit) {
          return walkCells(ray, leaf, t0, t1, CellTester<T>{ volume_, ray, query_, counters_, hit });
        });
    }
  }

  /// The rays still going through a leaf's marked blocks (only the box of the marked cells can
  /// give a hit: a packet that misses it is not walked), until none is left.
  void traceMarkedLeaf(const MarkedLeaf& leaf)
  {
    ++counters_.rayBoxTests;
    if (!bounds_.mayHit(bounds_.boxOf(leaf.box)))
    {
      return;
    }
    for (const MarkedBlock& block : leaf.blocks)
    {
      if (traceCellBlock(block))
      {
        return;
      }
    }
  }

  /// The rays still going through the marked cells of `block`; true when none is left.
  __attribute__((always_inline)) bool traceCellBlock(const MarkedBlock& block)
  {
    const std::uint64_t mask = block.mask;
    const CellBox& marked = block.marked;
    ++counters_.rayBoxTests;
    if (!bounds_.mayHit(bounds_.boxOf(marked)))
    {
      return false;
    }
    const BlockPart cells(block.origin, marked, bounds_.origin); // the packet's rays share their origin
    auto walk = [&](const IndexRay& ray, double t0, double t1, Hit& hit) {
      return walkMaskedCells(ray, cells, t0, t1, mask, CellTester<T, true>{ volume_, ray, query_, counters_, hit });
    };
    counters_.rayBoxTests += __builtin_popcountll(waiting_);
    RaySet entering = rays_.clip(bounds_, marked, waiting_, tNear_, tFar_);
    if (!entering)
    {
      return false;
    }
    if (!inLanes_)
    {
      for (; entering; entering &= entering - 1)
      {
        const int r = __builtin_ctzll(entering);
        walkOn(r, tNear_[r], tFar_[r], walk);
      }
      return !waiting_;
    }
    // The exact method with one iso-value: the block's cells for all rays at once (PacketCells.h),
    // a ray going on behind a translucent crossing staying in the lanes.
    const PacketInBlock packetInBlock{ cells, bounds_, rays_, tNear_, tFar_, query_.isoValues[0] };
    walkBlockCells(volume_, packetInBlock, mask, entering, counters_,
      [&](int r, const CellIndex& cell, double tIn, double tOut, double s)
      {
        const IndexRay ray = rays_.ray(r); // from its tMin as it stands
        Hit scratch;
        Hit& hit = hitOf(r, scratch);
        CellTester<T, true>{ volume_, ray, query_, counters_, hit }.visitSolved(cell, tIn, tOut, s);
        if (goesOnInBox(r, ray, hit, tNear_[r], tFar_[r]))
        {
          return true;
        }
        entering &= ~(RaySet(1) << r); // its walk of the block ends at the crossing
        return false;
      });
    return !waiting_;
  }

  /// Ray r walks [tNear, tFar] of a box with `walk(ray, t0, t1, hit)`, again from behind each
  /// translucent crossing.
  template<class Walk>
  void walkOn(int r, double tNear, double tFar, Walk&& walk)
  {
    for (;;)
    {
      const IndexRay ray = rays_.ray(r); // from its tMin as it stands
      Hit scratch;
      Hit& hit = hitOf(r, scratch);
      if (!walk(ray, tNear, tFar, hit) || !goesOnInBox(r, ray, hit, tNear, tFar))
      {
        return;
      }
    }
  }

  /// Where the cell test writes ray r's next crossing (it writes only a crossing): straight
  /// into r's first hit while it has none, else into `scratch`.
  Hit& hitOf(int r, Hit& scratch) { return found_ >> r & 1 ? scratch : hits_[r]; }

  /// A crossing of ray r found in a box (r's interval clipped to it: [tNear, tFar]; written by
  /// hitOf): recorded, and when the ray goes on behind it, true with tNear moved behind it.
  bool goesOnInBox(int r, const IndexRay& ray, const Hit& hit, double& tNear, double tFar)
  {
    found_ |= RaySet(1) << r;
    double tMin = ray.tMin;
    if (!goOn_(r, hit, tMin) || !(tMin <= ray.tMax))
    {
      waiting_ &= ~(RaySet(1) << r);
      return false;
    }
    // On behind the crossing: this box from the new tMin, then the boxes to come.
    rays_.tMin[r] = tMin;
    tNear = std::max(tNear, tMin);
    return tNear <= tFar;
  }

  const TypedVolume<T>& volume_;
  const HitQuery& query_;
  const PacketBounds& bounds_;
  TraversalCounters& counters_;
  Hit* hits_;
  GoOn& goOn_;
  PacketRays& rays_; ///< a ray that goes on behind a crossing gets a later tMin here
  CellBlockMasks* const masks_;
  const bool inLanes_;
  const int octant_;
  RaySet waiting_;                                                ///< rays still going
  RaySet found_ = 0;                                              ///< rays with a first hit in hits_
  alignas(16) double tNear_[MaxPacketRays], tFar_[MaxPacketRays]; ///< the rays' intervals in a box
  std::optional<MarkedLeaf> ownLeaf_; ///< a leaf's marked blocks, for this packet's own descent
};
} // namespace ISOKD_KERNEL_ISA
} // namespace detail
namespace detail
{
inline namespace ISOKD_KERNEL_ISA
{
/// Whether the packet traversal takes `rays` (padded here) as one packet: the tree, at least two
/// rays, an iso-value, and rays that qualify (see the file comment), with their `bounds`.
inline bool qualifies(PacketRays& rays, const HitQuery& query, PacketBounds& bounds)
{
  static_assert(MaxPacketRays <= 64, "one bit per ray");
  return query.acceleration == Acceleration::KdTree && rays.count >= 2 && query.isoCount > 0 &&
    packetBounds(rays, bounds);
}

/// findFirstHits for rays that do not qualify: ray by ray, the same hits and crossings.
template<class T, class GoOn>
std::uint64_t findFirstHitsOneByOne(const TypedVolume<T>& volume, const CellBox& cells, const PacketRays& rays,
  const HitQuery& query, TraversalCounters& counters, Hit* hits, GoOn& goOn)
{
  std::uint64_t found = 0;
  const auto trace = [&](const IndexRay& from) { return findFirstHit(volume, cells, from, query, counters); };
  for (int r = 0; r < rays.count; ++r)
  {
    found |= std::uint64_t(traceCrossings(r, rays.ray(r), trace, goOn, hits[r])) << r;
  }
  return found;
}
} // namespace ISOKD_KERNEL_ISA
} // namespace detail
inline namespace ISOKD_KERNEL_ISA
{

/// The first hits of the rays of `rays` (index space; padded here): returns the rays that hit
/// (bit r: ray r), and hits[r] of each is exactly the hit findFirstHit(rays.ray(r)) gives, the
/// counters included except rayBoxTests, which counts the packet's node tests plus the rays'
/// leaf tests (the work actually done). The entries of rays that hit nothing are not written
/// (a frame reads only the hits of the rays that hit; the misses are most rays of a frame).
///
/// Every crossing found is passed to `goOn(r, hit, tMin)`, front to back along ray r; when it
/// returns true (a translucent surface) ray r goes on from the `tMin` it sets, as if traced
/// again from there: the same crossings and intersect calls as a restart, without descending
/// the tree again (the packet's leaves come in each ray's order, so what lies behind a
/// crossing is in its leaf or in the leaves still to come). The rays' tMin may be moved so.
template<class T, class GoOn = detail::StopAtFirstHit>
std::uint64_t findFirstHits(const TypedVolume<T>& volume, const CellBox& cells, detail::PacketRays& rays,
  const HitQuery& query, TraversalCounters& counters, Hit* hits, GoOn&& goOn = {})
{
  detail::PacketBounds bounds;
  if (!detail::qualifies(rays, query, bounds))
  {
    return detail::findFirstHitsOneByOne(volume, cells, rays, query, counters, hits, goOn);
  }
  return detail::PacketTracer<T, std::remove_reference_t<GoOn>>(volume, rays, query, bounds, counters, hits, goOn)
    .descendAll();
}

} // namespace ISOKD_KERNEL_ISA
} // namespace isokd
