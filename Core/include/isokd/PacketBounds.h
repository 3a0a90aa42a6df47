// A packet of coherent rays (a block of pixels of a pinhole camera), as the packet traversal
// (PacketTraversal.h) sees it: what its rays share, the bounds of what they do not, and their
// components laid out ray by ray for loops over the whole packet.
#pragma once

#include "isokd/Ray.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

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

/// The bounds of a packet whose rays qualify (see the file comment); false otherwise. The
/// conditions are gathered without branches: this runs for every packet of every frame.
inline bool packetBounds(const IndexRay* rays, int count, PacketBounds& p)
{
  p.origin = rays[0].origin;
  bool qualifies = true;
  for (int a = 0; a < 3; ++a)
  {
    qualifies &= std::isfinite(p.origin[a]) && std::floor(p.origin[a]) != p.origin[a];
    p.positive[a] = rays[0].direction[a] > 0.0;
    p.inverseLow[a] = p.inverseHigh[a] = rays[0].inverseDirection[a];
  }
  p.tMinLow = rays[0].tMin;
  p.tMaxHigh = rays[0].tMax;
  for (int r = 0; r < count; ++r)
  {
    const IndexRay& ray = rays[r];
    // IndexRay::finite() with the origin's finiteness from p.origin's, and tMin >= 0.
    qualifies &= (ray.origin.x == p.origin.x) & (ray.origin.y == p.origin.y) & (ray.origin.z == p.origin.z) &
      std::isfinite(ray.tMin) & (ray.tMin >= 0.0) & (ray.tMin <= ray.tMax);
    for (int a = 0; a < 3; ++a)
    {
      const double d = ray.direction[a], inverse = ray.inverseDirection[a];
      qualifies &= (p.positive[a] ? d > 0.0 : d < 0.0) & std::isfinite(d) & std::isfinite(inverse);
      p.inverseLow[a] = std::min(p.inverseLow[a], inverse);
      p.inverseHigh[a] = std::max(p.inverseHigh[a], inverse);
    }
    p.tMinLow = std::min(p.tMinLow, ray.tMin);
    p.tMaxHigh = std::max(p.tMaxHigh, ray.tMax);
  }
  return qualifies;
}

/// The packet's rays laid out by component: for the slab test of all rays against a box at once
/// (a loop the compiler vectorises; the products are clipToBox's, so are the results) and for
/// the lanes of the block walk (PacketCells.h).
struct PacketSlabs
{
  alignas(16) double inverse[3][MaxPacketRays], direction[3][MaxPacketRays];
  alignas(16) double tMin[MaxPacketRays], tMax[MaxPacketRays];

  PacketSlabs(const IndexRay* rays, int count)
  {
    for (int r = 0; r < MaxPacketRays; ++r)
    {
      const IndexRay& ray = rays[r < count ? r : 0];
      for (int a = 0; a < 3; ++a)
      {
        inverse[a][r] = ray.inverseDirection[a];
        direction[a][r] = ray.direction[a];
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

} // namespace isokd
