// First hits of a packet of coherent rays (a block of pixels of a pinhole camera) through the
// min/max kD-tree, after the packet traversal of Wald et al., "Faster Isosurface Ray Tracing
// using Implicit KD-Trees" (TVCG 2005), with the packet culled against node boxes by interval
// arithmetic over its rays' reciprocal directions (as Boulos et al. 2007 do for frusta).
//
// The packet descends the tree once: a node is fetched, range-tested and box-tested once for
// all rays, with no per-ray state. At a leaf the packet takes the leaf's 4x4x4-cell blocks in
// its rays' order (LeafCells.h); each ray still waiting for its hit clips itself to a block's
// part of the leaf (the slab test of Ray.h) and visits the part's marked cells with the
// single-ray cell test. Without block masks each ray walks the leaf with the 3-D DDA. That
// gives each ray exactly the single-ray traversal's answer (FirstHit.h):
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

#include <cmath>
#include <cstdint>
#include <vector>

namespace isokd
{

/// Most rays in one packet (one bit each in a mask).
constexpr int MaxPacketRays = 64;

namespace detail
{
/// What the packet shares, and the bounds of what its rays do not.
struct PacketBounds
{
  glm::dvec3 origin;
  glm::dvec3 inverseLow, inverseHigh; ///< per axis, min and max of the rays' 1/direction
  bool positive[3];                   ///< direction sign per axis (the same for every ray)
  double tMinLow, tMaxHigh;           ///< min of the rays' tMin, max of their tMax

  /// Whether some ray of the packet may meet `box` (never false when one does). Inlined: it
  /// runs at every node a packet visits.
  __attribute__((always_inline)) bool mayHit(const CellBox& box) const
  {
    double t0 = tMinLow, t1 = tMaxHigh;
    for (int a = 0; a < 3; ++a)
    {
      const double entry = (positive[a] ? box.lo[a] : box.hi[a]) - origin[a];
      const double exit = (positive[a] ? box.hi[a] : box.lo[a]) - origin[a];
      const double e0 = entry * inverseLow[a], e1 = entry * inverseHigh[a];
      const double x0 = exit * inverseLow[a], x1 = exit * inverseHigh[a];
      t0 = std::max(t0, std::min(e0, e1));
      t1 = std::min(t1, std::max(x0, x1));
    }
    return t0 <= t1;
  }
};

/// The bounds of a packet whose rays qualify (see the file comment); false otherwise.
inline bool packetBounds(const IndexRay* rays, int count, PacketBounds& p)
{
  p.origin = rays[0].origin;
  for (int a = 0; a < 3; ++a)
  {
    if (!std::isfinite(p.origin[a]) || std::floor(p.origin[a]) == p.origin[a])
    {
      return false;
    }
    p.positive[a] = rays[0].direction[a] > 0.0;
    p.inverseLow[a] = p.inverseHigh[a] = rays[0].inverseDirection[a];
  }
  p.tMinLow = rays[0].tMin;
  p.tMaxHigh = rays[0].tMax;
  for (int r = 0; r < count; ++r)
  {
    const IndexRay& ray = rays[r];
    if (!ray.finite() || ray.origin != p.origin || !(ray.tMin >= 0.0))
    {
      return false;
    }
    for (int a = 0; a < 3; ++a)
    {
      const double d = ray.direction[a];
      if (!(p.positive[a] ? d > 0.0 : d < 0.0) || !std::isfinite(ray.inverseDirection[a]))
      {
        return false;
      }
      p.inverseLow[a] = std::min(p.inverseLow[a], ray.inverseDirection[a]);
      p.inverseHigh[a] = std::max(p.inverseHigh[a], ray.inverseDirection[a]);
    }
    p.tMinLow = std::min(p.tMinLow, ray.tMin);
    p.tMaxHigh = std::max(p.tMaxHigh, ray.tMax);
  }
  return true;
}

/// The packet's rays laid out by component, for the slab test of all rays against a leaf at
/// once (a loop the compiler vectorises). The products are clipToBox's, so are the results.
struct PacketSlabs
{
  alignas(16) double inverse[3][MaxPacketRays];
  alignas(16) double tMin[MaxPacketRays], tMax[MaxPacketRays];

  PacketSlabs(const IndexRay* rays, int count)
  {
    for (int r = 0; r < MaxPacketRays; ++r)
    {
      const IndexRay& ray = rays[r < count ? r : 0];
      for (int a = 0; a < 3; ++a)
      {
        inverse[a][r] = ray.inverseDirection[a];
      }
      tMin[r] = r < count ? ray.tMin : 1.0; // padding rays have an empty interval
      tMax[r] = r < count ? ray.tMax : 0.0;
    }
  }

  /// The rays whose [tMin, tMax] meets `box`, each ray's interval clipped to it in t0, t1.
  std::uint64_t clip(const PacketBounds& p, const CellBox& box, double* t0, double* t1) const
  {
    double entry[3], exit[3];
    for (int a = 0; a < 3; ++a)
    {
      entry[a] = (p.positive[a] ? box.lo[a] : box.hi[a]) - p.origin[a];
      exit[a] = (p.positive[a] ? box.hi[a] : box.lo[a]) - p.origin[a];
    }
    for (int r = 0; r < MaxPacketRays; ++r)
    {
      double near = tMin[r], far = tMax[r];
      for (int a = 0; a < 3; ++a)
      {
        near = std::max(near, entry[a] * inverse[a][r]);
        far = std::min(far, exit[a] * inverse[a][r]);
      }
      t0[r] = near;
      t1[r] = far;
    }
    std::uint64_t inside = 0;
    for (int r = 0; r < MaxPacketRays; ++r)
    {
      inside |= std::uint64_t(t0[r] <= t1[r]) << r;
    }
    return inside;
  }
};
} // namespace detail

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
      // The rays still going that enter `box` walk it with `walk(ray, t0, t1, hit)`, again from
      // behind each translucent crossing.
      auto traceBox = [&](const CellBox& box, auto&& walk)
      {
        alignas(16) double tNear[MaxPacketRays], tFar[MaxPacketRays];
        counters.rayBoxTests += __builtin_popcountll(waiting);
        for (Mask m = waiting & slabs.clip(bounds, box, tNear, tFar); m; m &= m - 1)
        {
          const int r = __builtin_ctzll(m);
          for (;;)
          {
            const IndexRay& ray = *current[r];
            Hit hit;
            if (!walk(ray, tNear[r], tFar[r], hit))
            {
              break;
            }
            if (!hits[r].found)
            {
              hits[r] = hit;
            }
            onward[r] = ray;
            if (!goOn(r, hit, onward[r].tMin) || !(onward[r].tMin <= onward[r].tMax))
            {
              waiting &= ~(Mask(1) << r);
              break;
            }
            // On behind the crossing: this box from the new tMin, then the boxes to come.
            current[r] = &onward[r];
            slabs.tMin[r] = onward[r].tMin;
            tNear[r] = std::max(tNear[r], onward[r].tMin);
            if (!(tNear[r] <= tFar[r]))
            {
              break;
            }
          }
        }
      };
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
            if (bounds.mayHit(marked))
            {
              const BlockPart block(origin, marked, bounds.origin); // the packet's rays share their origin
              traceBox(marked,
                [&](const IndexRay& ray, double t0, double t1, Hit& hit)
                {
                  return walkMaskedCells(
                    ray, block, t0, t1, mask, detail::CellTester<T, true>{ volume, ray, query, counters, hit });
                });
            }
            return !waiting;
          });
      }
      else
      {
        traceBox(e.box,
          [&](const IndexRay& ray, double t0, double t1, Hit& hit) {
            return walkCells(ray, e.box, t0, t1, detail::CellTester<T>{ volume, ray, query, counters, hit });
          });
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
