// A packet of coherent rays (a block of pixels of a pinhole camera), as the packet traversal
// (PacketTraversal.h) sees it: what its rays share, the bounds of what they do not, and their
// components laid out ray by ray for loops over the whole packet.
#pragma once

#include "kernels/KernelIsa.h"

#include "isokd/Ray.h"
#include "kernels/Lanes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace isokd
{
inline namespace ISOKD_KERNEL_ISA
{

/// Most rays in one packet (one bit each in a mask).
constexpr int MaxPacketRays = 64;

} // namespace ISOKD_KERNEL_ISA
namespace detail
{
inline namespace ISOKD_KERNEL_ISA
{
/// A box of cells as a packet meets it: per axis the offsets from the packet's origin to the
/// plane its rays enter by and to the plane they leave by (they share one direction sign per
/// axis), plane - origin as each ray's slab test takes them.
struct PacketBox
{
  double entry[3], exit[3];
};

/// What the packet shares, and the bounds of what its rays do not.
struct PacketBounds
{
  glm::dvec3 origin;
  glm::dvec3 inverseLow, inverseHigh; ///< per axis, min and max of the rays' 1/direction
  bool positive[3];                   ///< direction sign per axis (the same for every ray)
  double tMinLow, tMaxHigh;           ///< min of the rays' tMin, max of their tMax

  /// The rays' direction octant, as the block and cell orders take it (LeafCells.h): bit a set
  /// when they go down axis a.
  int octant() const { return (positive[0] ? 0 : 1) | (positive[1] ? 0 : 2) | (positive[2] ? 0 : 4); }

  /// `box` as the packet meets it.
  __attribute__((always_inline)) PacketBox boxOf(const CellBox& box) const
  {
    PacketBox b;
    for (int a = 0; a < 3; ++a)
    {
      b.entry[a] = (positive[a] ? box.lo[a] : box.hi[a]) - origin[a];
      b.exit[a] = (positive[a] ? box.hi[a] : box.lo[a]) - origin[a];
    }
    return b;
  }
  /// Cuts `box` at the plane of offset `offset` on `axis`, keeping its part above the plane
  /// (`keepHigh`) or below.
  __attribute__((always_inline)) void cut(PacketBox& box, int axis, bool keepHigh, double offset) const
  {
    (keepHigh == positive[axis] ? box.entry : box.exit)[axis] = offset;
  }
  /// Whether some ray of the packet may meet `box` (never false when one does). Inlined: it
  /// runs at every node a packet visits.
  __attribute__((always_inline)) bool mayHit(const PacketBox& box) const
  {
    double t0 = tMinLow, t1 = tMaxHigh;
    for (int a = 0; a < 3; ++a)
    {
      const double e0 = box.entry[a] * inverseLow[a], e1 = box.entry[a] * inverseHigh[a];
      const double x0 = box.exit[a] * inverseLow[a], x1 = box.exit[a] * inverseHigh[a];
      t0 = std::max(t0, std::min(e0, e1));
      t1 = std::min(t1, std::max(x0, x1));
    }
    return t0 <= t1;
  }
};

/// The rays of a packet laid out by component, ray by ray: the packet traversal's loops over
/// all rays (the slab test below; the lanes of PacketCells.h) read them straight from here, and
/// each ray's IndexRay is made from them when a single-ray step needs it.
struct PacketRays
{
  alignas(32) double origin[3][MaxPacketRays];
  alignas(32) double direction[3][MaxPacketRays], inverse[3][MaxPacketRays];
  alignas(32) double tMin[MaxPacketRays], tMax[MaxPacketRays];
  int count = 0; ///< the rays added; entries beyond are padding (packetBounds)

  /// Appends a ray (at most MaxPacketRays).
  __attribute__((always_inline)) void add(const IndexRay& ray)
  {
    const int r = count++;
    for (int a = 0; a < 3; ++a)
    {
      origin[a][r] = ray.origin[a];
      direction[a][r] = ray.direction[a];
      inverse[a][r] = ray.inverseDirection[a];
    }
    tMin[r] = ray.tMin;
    tMax[r] = ray.tMax;
  }

  /// The packet of the n world rays of `world` in index space: each as add(IndexRay(world.ray(i),
  /// volumeOrigin, inverseSpacing)) to the last bit, WideLanes::count rays at a time.
  void assign(const RaysByComponent& world, int n, const glm::dvec3& volumeOrigin, const glm::dvec3& inverseSpacing);

  /// Ray r as added, with its interval as it stands now.
  IndexRay ray(int r) const
  {
    IndexRay ray;
    for (int a = 0; a < 3; ++a)
    {
      ray.origin[a] = origin[a][r];
      ray.direction[a] = direction[a][r];
      ray.inverseDirection[a] = inverse[a][r];
    }
    ray.tMin = tMin[r];
    ray.tMax = tMax[r];
    return ray;
  }

  /// The rays of `which` whose [tMin, tMax] meets `box`, each such ray's interval clipped to it
  /// in t0, t1, with the products of clipToBox, so the same results (clipRaysIn; WideLanes::count
  /// rays at a time). Only the groups of lanes holding a ray of `which` are computed.
  std::uint64_t clip(const PacketBounds& p, const CellBox& box, std::uint64_t which, double* t0, double* t1) const;
};

/// PacketRays::clip with L::count rays at a time (Lanes.h).
template<class L>
__attribute__((always_inline)) inline std::uint64_t clipRaysIn(
  const PacketRays& rays, const PacketBounds& p, const CellBox& box, std::uint64_t which, double* t0, double* t1)
{
  using Values = typename L::Values;
  const PacketBox planes = p.boxOf(box);
  std::uint64_t inside = 0;
  for (std::uint64_t groups = groupsOf<L>(which); groups; groups &= groups - 1)
  {
    const int r = __builtin_ctzll(groups);
    Values near = lanesAt<L>(&rays.tMin[r]), far = lanesAt<L>(&rays.tMax[r]);
    for (int a = 0; a < 3; ++a)
    {
      const Values inverse = lanesAt<L>(&rays.inverse[a][r]);
      const Values in = planes.entry[a] * inverse, out = planes.exit[a] * inverse;
      near = near < in ? in : near; // std::max(near, in)
      far = out < far ? out : far;  // std::min(far, out)
    }
    std::memcpy(&t0[r], &near, sizeof near);
    std::memcpy(&t1[r], &far, sizeof far);
    inside |= raysOf<L>(near <= far, r);
  }
  return inside & which;
}

inline std::uint64_t PacketRays::clip(
  const PacketBounds& p, const CellBox& box, std::uint64_t which, double* t0, double* t1) const
{
  return clipRaysIn<WideLanes>(*this, p, box, which, t0, t1);
}

/// PacketRays::assign with L::count rays at a time (IndexRay's arithmetic in the lanes), the
/// last n % L::count by IndexRay.
template<class L>
__attribute__((always_inline)) inline void assignRaysIn(PacketRays& rays, const RaysByComponent& world, int n,
  const glm::dvec3& volumeOrigin, const glm::dvec3& inverseSpacing)
{
  using Values = typename L::Values;
  static_assert(MaxPacketRays <= RaysByComponent::MaxRays, "a packet's world rays fit");
  int r = 0;
  for (; r + L::count <= n; r += L::count)
  {
    for (int a = 0; a < 3; ++a)
    {
      const Values origin = (lanesAt<L>(&world.origin[a][r]) - volumeOrigin[a]) * inverseSpacing[a];
      const Values direction = lanesAt<L>(&world.direction[a][r]) * inverseSpacing[a];
      const Values inverse = direction != 0.0 ? 1.0 / direction : Values{} + Infinity; // +inf for -0 too
      std::memcpy(&rays.origin[a][r], &origin, sizeof origin);
      std::memcpy(&rays.direction[a][r], &direction, sizeof direction);
      std::memcpy(&rays.inverse[a][r], &inverse, sizeof inverse);
    }
    const Values from = Values{}, to = Values{} + Infinity;
    std::memcpy(&rays.tMin[r], &from, sizeof from);
    std::memcpy(&rays.tMax[r], &to, sizeof to);
  }
  rays.count = r;
  for (; r < n; ++r)
  {
    rays.add(IndexRay(world.ray(r), volumeOrigin, inverseSpacing));
  }
}

inline void PacketRays::assign(
  const RaysByComponent& world, int n, const glm::dvec3& volumeOrigin, const glm::dvec3& inverseSpacing)
{
  assignRaysIn<WideLanes>(*this, world, n, volumeOrigin, inverseSpacing);
}

/// packetBounds with L::count rays at a time (Lanes.h), without branches: this runs for every
/// packet of every frame.
template<class L>
__attribute__((always_inline)) inline bool packetBoundsIn(PacketRays& rays, PacketBounds& p)
{
  using Values = typename L::Values;
  using LaneMask = typename L::LaneMask;
  const int count = rays.count;
  if (count < 1)
  {
    return false;
  }
  for (int r = count; r < MaxPacketRays; ++r)
  {
    for (int a = 0; a < 3; ++a)
    {
      rays.origin[a][r] = rays.origin[a][0];
      rays.direction[a][r] = rays.direction[a][0];
      rays.inverse[a][r] = rays.inverse[a][0];
    }
    rays.tMin[r] = 1.0; // padding rays have an empty interval
    rays.tMax[r] = 0.0;
  }
  bool qualifies = true;
  Values inverseLow[3], inverseHigh[3];
  for (int a = 0; a < 3; ++a)
  {
    p.origin[a] = rays.origin[a][0];
    qualifies &= std::isfinite(p.origin[a]) && std::floor(p.origin[a]) != p.origin[a];
    p.positive[a] = rays.direction[a][0] > 0.0;
    inverseLow[a] = inverseHigh[a] = Values{} + rays.inverse[a][0];
  }
  // Per ray (IndexRay::finite() and the conditions of the file comment): the shared origin, a
  // finite direction of the packet's sign and a finite inverse per axis, 0 <= tMin <= tMax
  // with tMin finite. NaNs fail every comparison.
  const Values largest = Values{} + std::numeric_limits<double>::max();
  Values tMinLow = Values{} + rays.tMin[0], tMaxHigh = Values{} + rays.tMax[0];
  LaneMask holds = LaneMask{} - 1;
  for (int r = 0; r < MaxPacketRays; r += L::count)
  {
    const LaneMask real = (laneIndices<L>() + r) < count;
    const Values tMin = lanesAt<L>(&rays.tMin[r]), tMax = lanesAt<L>(&rays.tMax[r]);
    holds &= ~real | ((tMin >= 0.0) & (tMin <= largest) & (tMin <= tMax));
    tMinLow = (real & (tMin < tMinLow)) ? tMin : tMinLow;
    tMaxHigh = (real & (tMax > tMaxHigh)) ? tMax : tMaxHigh;
    for (int a = 0; a < 3; ++a)
    {
      const Values origin = lanesAt<L>(&rays.origin[a][r]), direction = lanesAt<L>(&rays.direction[a][r]);
      const Values inverse = lanesAt<L>(&rays.inverse[a][r]);
      const Values along = p.positive[a] ? direction : -direction, size = inverse < 0.0 ? -inverse : inverse;
      holds &= (origin == p.origin[a]) & (along > 0.0) & (along <= largest) & (size <= largest);
      inverseLow[a] = inverse < inverseLow[a] ? inverse : inverseLow[a];
      inverseHigh[a] = inverse > inverseHigh[a] ? inverse : inverseHigh[a];
    }
  }
  std::int64_t allHold = holds[0];
  for (int a = 0; a < 3; ++a)
  {
    p.inverseLow[a] = inverseLow[a][0];
    p.inverseHigh[a] = inverseHigh[a][0];
  }
  p.tMinLow = tMinLow[0];
  p.tMaxHigh = tMaxHigh[0];
  for (int lane = 1; lane < L::count; ++lane)
  {
    allHold &= holds[lane];
    for (int a = 0; a < 3; ++a)
    {
      p.inverseLow[a] = std::min(p.inverseLow[a], inverseLow[a][lane]);
      p.inverseHigh[a] = std::max(p.inverseHigh[a], inverseHigh[a][lane]);
    }
    p.tMinLow = std::min(p.tMinLow, tMinLow[lane]);
    p.tMaxHigh = std::max(p.tMaxHigh, tMaxHigh[lane]);
  }
  return qualifies && allHold == -1;
}

/// The bounds of a packet whose rays qualify (see the file comment); false otherwise. Fills the
/// entries after the rays with padding first: ray 0's origin and direction with an empty
/// interval, so that whole groups of lanes can be read.
inline bool packetBounds(PacketRays& rays, PacketBounds& p)
{
  return packetBoundsIn<WideLanes>(rays, p);
}
} // namespace ISOKD_KERNEL_ISA
} // namespace detail
} // namespace isokd
