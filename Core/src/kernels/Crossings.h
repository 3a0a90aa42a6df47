// A ray's crossings of the iso-surfaces front to back: going on behind a crossing (translucent
// surfaces) and adding the crossings up. The traversals report each crossing to a `goOn(r, hit,
// tMin)` callback: false ends ray r; true makes it go on from the tMin it sets, as if it were
// traced again from there. traceCrossings does that for rays traced one at a time (rays that
// no packet takes, rays of crop boxes); PacketTracer::goesOnInBox does the same inside the box
// a packet walks, without descending the tree again.
#pragma once

#include "kernels/KernelIsa.h"

#include "isokd/Types.h"
#include "kernels/PixelWriting.h"

#include <algorithm>
#include <cmath>

namespace isokd::detail
{
inline namespace ISOKD_KERNEL_ISA
{

/// The goOn of traversals that want first hits only: every ray stops at its first crossing.
struct StopAtFirstHit
{
  bool operator()(int, const Hit&, double&) const { return false; }
};

/// Where a ray goes on behind a crossing at t: this far behind it (in t: world distance), far
/// below a voxel and far above a simple root's error (refined to about 1e-12 of a cell segment;
/// a double root, refined only to a step of 1e-7 of the segment, may be off by as much).
class CrossingStep
{
public:
  explicit CrossingStep(const glm::dvec3& spacing)
    : step_(1e-7 * std::min({ std::fabs(spacing.x), std::fabs(spacing.y), std::fabs(spacing.z) }))
  {
  }
  double onwardFrom(double t) const { return t + std::max(step_, 1e-15 * t); }

private:
  double step_;
};

/// Ray r's crossings from `from` (a ray from its tMin on): `first` is set to the first crossing
/// `trace(from)` finds, then each crossing goes to `goOn(r, hit, from.tMin)` and, while that
/// says to go on, the next is traced from the tMin it set. Returns whether the ray hit.
template<class R, class Trace, class GoOn>
bool traceCrossings(int r, R from, Trace&& trace, GoOn& goOn, Hit& first)
{
  Hit hit = trace(from);
  if (!hit.found)
  {
    return false;
  }
  first = hit;
  while (goOn(r, hit, from.tMin) && from.tMin <= from.tMax)
  {
    hit = trace(from);
    if (!hit.found)
    {
      break;
    }
  }
  return true;
}

/// Adds a crossing of `opacity` behind what `acc` holds (front to back) to its alpha; returns
/// the weight of the crossing's colour in acc.color (added once it is shaded).
inline double addCrossing(Accumulated& acc, double opacity)
{
  const double weight = (1.0 - acc.alpha) * opacity;
  acc.alpha += weight;
  return weight;
}

/// Whether a ray goes on behind a crossing of `opacity` that gave it `acc` (a translucent
/// surface, not yet saturated).
inline bool goesOnBehind(const Accumulated& acc, double opacity)
{
  return opacity < 1.0 && acc.alpha < 0.99;
}

} // namespace ISOKD_KERNEL_ISA
} // namespace isokd::detail
