// Packets that descend the kD-tree together (findFirstHitsOfGroup): the neighbouring pixel
// blocks of a frame, each node tested once for all of them.
#pragma once

#include "kernels/KernelIsa.h"

#include "kernels/PacketTraversal.h"

#include <algorithm>
#include <cstdint>
#include <new>

namespace isokd
{
namespace detail
{
inline namespace ISOKD_KERNEL_ISA
{
/// The bounds of `count` packets' bounds together (packets of one origin and signs).
inline PacketBounds unionOf(const PacketBounds* bounds, int count)
{
  PacketBounds all = bounds[0];
  for (int p = 1; p < count; ++p)
  {
    for (int a = 0; a < 3; ++a)
    {
      all.inverseLow[a] = std::min(all.inverseLow[a], bounds[p].inverseLow[a]);
      all.inverseHigh[a] = std::max(all.inverseHigh[a], bounds[p].inverseHigh[a]);
    }
    all.tMinLow = std::min(all.tMinLow, bounds[p].tMinLow);
    all.tMaxHigh = std::max(all.tMaxHigh, bounds[p].tMaxHigh);
  }
  return all;
}

/// The descent of the tree with the bounds `all` of the packets of `tracers`, each visiting the
/// leaves it meets (with cell masks, a leaf's marked blocks are found once for them all).
template<class T, class Tracer>
void descendTogether(const TypedVolume<T>& volume, const HitQuery& query, const PacketBounds& all,
  TraversalCounters& counters, Tracer* tracers, int count)
{
  CellBlockMasks* const masks = query.blockMasks;
  const int octant = all.octant();
  MarkedLeaf marked;
  descendTree(query, all, counters,
    [&](const CellBox& leaf, const PacketBox& planes)
    {
      if (masks)
      {
        // No packet meets the marked cells' box where the group's bounds do not.
        ++counters.rayBoxTests;
        if (!marked.find(leaf, octant, *masks, volume, query) || !all.mayHit(all.boxOf(marked.box)))
        {
          return false;
        }
      }
      bool done = true;
      for (int p = 0; p < count; ++p)
      {
        done &= tracers[p].visitLeaf(leaf, planes, masks ? &marked : nullptr);
      }
      return done;
    });
}
} // namespace ISOKD_KERNEL_ISA
} // namespace detail
inline namespace ISOKD_KERNEL_ISA
{

/// Most packets that descend the tree together (findFirstHitsOfGroup).
constexpr int MaxGroupPackets = 16;

/// One packet of a group (findFirstHitsOfGroup): its rays, where its hits go, its goOn, and the
/// rays that hit (bit r: ray r), written by the traversal.
template<class GoOn>
struct GroupPacket
{
  detail::PacketRays* rays;
  Hit* hits;
  GoOn* goOn;
  std::uint64_t found;
};

/// Up to MaxGroupPackets packets traced together.
template<class GoOn>
struct PacketGroup
{
  GroupPacket<GoOn> packets[MaxGroupPackets];
  int count = 0;
};

/// findFirstHits for the packets of `group` at once: each packet's found and hits exactly as
/// findFirstHits(volume, cells, *p.rays, query, counters, p.hits, *p.goOn) gives them, and the
/// same counters but for rayBoxTests. Packets that qualify and share their origin and
/// direction signs (the neighbouring blocks of a pinhole camera) descend the tree once, with
/// the union of their bounds: each node is tested once for all of them, and at each leaf each
/// packet tests the leaf with its own bounds. A node that one packet's bounds may hit, the
/// union's may hit too (mayHit is monotone in the bounds and in the box), and the near child
/// is the same for all, so each packet gets the leaves it would get alone, in its order.
/// rayBoxTests counts the group's node tests and the packets' leaf tests.
template<class T, class GoOn>
void findFirstHitsOfGroup(const TypedVolume<T>& volume, const CellBox& cells, const HitQuery& query,
  TraversalCounters& counters, PacketGroup<GoOn>& group)
{
  using Tracer = detail::PacketTracer<T, GoOn>;
  const int count = group.count;
  detail::PacketBounds bounds[MaxGroupPackets];
  bool qualified[MaxGroupPackets], together = count > 1;
  for (int p = 0; p < count; ++p)
  {
    qualified[p] = detail::qualifies(*group.packets[p].rays, query, bounds[p]);
    together = together && qualified[p];
    for (int a = 0; a < 3 && together; ++a)
    {
      together = bounds[p].origin[a] == bounds[0].origin[a] && bounds[p].positive[a] == bounds[0].positive[a];
    }
  }
  if (!together)
  {
    for (int p = 0; p < count; ++p) // as findFirstHits, with the bounds found above
    {
      GroupPacket<GoOn>& packet = group.packets[p];
      packet.found = qualified[p]
        ? Tracer(volume, *packet.rays, query, bounds[p], counters, packet.hits, *packet.goOn).descendAll()
        : detail::findFirstHitsOneByOne(volume, cells, *packet.rays, query, counters, packet.hits, *packet.goOn);
    }
    return;
  }
  // The packets' tracers, made in place (an array of std::optional would be zeroed whole first).
  struct Tracers
  {
    union
    {
      Tracer of[MaxGroupPackets];
    };
    int made = 0;
    Tracers() {}
    ~Tracers()
    {
      for (int p = 0; p < made; ++p)
      {
        of[p].~Tracer();
      }
    }
  } tracers;
  for (; tracers.made < count; ++tracers.made)
  {
    GroupPacket<GoOn>& packet = group.packets[tracers.made];
    ::new (&tracers.of[tracers.made])
      Tracer(volume, *packet.rays, query, bounds[tracers.made], counters, packet.hits, *packet.goOn);
  }
  detail::descendTogether(volume, query, detail::unionOf(bounds, count), counters, tracers.of, count);
  for (int p = 0; p < count; ++p)
  {
    group.packets[p].found = tracers.of[p].finish();
  }
}

} // namespace ISOKD_KERNEL_ISA
} // namespace isokd
