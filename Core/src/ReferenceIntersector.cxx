// Reference first hit: plane-crossing cell enumeration + branch-and-bound root isolation.
#include "kernels/ReferenceIntersector.h"

#include "kernels/CellIntersection.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace isokd
{

namespace
{
/// Work limit per cell and iso-value: a ray halving sub-segments down to 1e-9 cells along a
/// near-tangency of the whole segment would otherwise take seconds.
constexpr int MaxSubSegments = 20000;

struct CellSearch
{
  const double* corners;
  glm::dvec3 cellOrigin;
  const IndexRay& ray;
  double iso;
  double slack;                 ///< rounding allowance of the bounds
  double zero;                  ///< the tie rule: |f| at most this counts as equal to the iso-value
  double grazingLimit;          ///< |f| below this at a touch flags the ray as grazing
  double minimumLength;         ///< in t units: sub-segments shorter than this are not split
  int budget;                   ///< sub-segments left to examine (bounds the work near tangencies)
  double firstTouch = Infinity; ///< earliest near-tangent touch (or exhausted search) seen
  bool startsInside = false;    ///< the side of the cell segment's start

  double f(double t) const { return trilinear(corners, clampLocal(ray.at(t) - cellOrigin)) - iso; }
  static glm::dvec3 clampLocal(const glm::dvec3& p) { return glm::clamp(p, glm::dvec3(0.0), glm::dvec3(1.0)); }

  /// The side of the iso-value a value is on: at or above it (within `zero`) is inside, as in
  /// VTK's contour filters and the Exact method.
  bool inside(double value) const { return value >= -zero; }

  /// Whether [t0, t1] may hold a point on the other side than the segment start, from the
  /// exact value bounds of the trilinear field over the bounding box of the ray segment.
  bool mayChangeSide(double t0, double t1) const
  {
    const glm::dvec3 p0 = clampLocal(ray.at(t0) - cellOrigin), p1 = clampLocal(ray.at(t1) - cellOrigin);
    const glm::dvec3 lo = glm::min(p0, p1), hi = glm::max(p0, p1);
    double vmin = Infinity, vmax = -Infinity;
    for (int n = 0; n < 8; ++n)
    {
      const double v = trilinear(corners, boxCorner(lo, hi, n));
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
    return startsInside ? vmin - slack < iso - zero : vmax + slack >= iso - zero;
  }

  /// First point in [t0, t1] (f0 = f(t0), f1 = f(t1); t0 on the start side) where the ray
  /// changes side, or a negative-infinity marker.
  double search(double t0, double t1, double f0, double f1)
  {
    if (!mayChangeSide(t0, t1))
    {
      return -Infinity;
    }
    if (--budget < 0)
    {
      // Too many sub-segments near a tangency: give up on this one and flag the ray.
      firstTouch = std::min(firstTouch, t0);
      return -Infinity;
    }
    if (t1 - t0 <= minimumLength)
    {
      if (inside(f1) != startsInside)
      {
        if (std::fabs(f0) <= zero)
        {
          return t0; // leaves a value equal to the iso-value
        }
        if (std::fabs(f1) <= zero)
        {
          return t1; // reaches a value equal to the iso-value from below
        }
        return t0 + (t1 - t0) * (f0 / (f0 - f1));
      }
      const double fm = std::fabs(f(0.5 * (t0 + t1)));
      if (fm < grazingLimit && std::min({ std::fabs(f0), fm, std::fabs(f1) }) > zero)
      {
        // The field comes near the iso-value without reaching or crossing it. (Reaching it, a
        // tie, is decided by the rule above and is no reason for doubt.)
        firstTouch = std::min(firstTouch, t0);
      }
      return -Infinity;
    }
    const double tm = 0.5 * (t0 + t1);
    const double fm = f(tm);
    const double left = search(t0, tm, f0, fm);
    return left != -Infinity ? left : search(tm, t1, fm, f1);
  }
};
/// Every crossing of an integer grid plane by `ray` between t0 and t1, with t0 and t1, sorted:
/// consecutive pairs bound the ray's pieces inside single cells.
std::vector<double> gridCrossings(const IndexRay& ray, double t0, double t1)
{
  std::vector<double> crossings{ t0, t1 };
  for (int a = 0; a < 3; ++a)
  {
    if (ray.direction[a] == 0.0)
    {
      continue;
    }
    const double p0 = ray.at(t0)[a], p1 = ray.at(t1)[a];
    const int first = int(std::ceil(std::min(p0, p1))), last = int(std::floor(std::max(p0, p1)));
    for (int plane = first; plane <= last; ++plane)
    {
      const double t = (plane - ray.origin[a]) / ray.direction[a];
      if (t > t0 && t < t1)
      {
        crossings.push_back(t);
      }
    }
  }
  std::sort(crossings.begin(), crossings.end());
  return crossings;
}

/// The reference search along one piece [ta, tb] of the ray inside one cell, for every iso-value.
template<class T>
struct PieceSearch
{
  const TypedVolume<T>& typed;
  const CellBox& cells;
  const IndexRay& ray;
  const double* isoValues;
  int isoCount;
  double grazingDistance; ///< grazingFraction of the value range
  double cellsPerT;
  double firstTouch = Infinity; ///< the earliest touch any piece's search met

  /// The first crossing of any iso-value in [ta, tb]; Infinity when none.
  double firstCrossing(double ta, double tb)
  {
    const glm::dvec3 mid = ray.at(0.5 * (ta + tb));
    CellIndex c;
    for (int a = 0; a < 3; ++a)
    {
      c[a] = std::clamp(int(std::floor(mid[a])), cells.lo[a], cells.hi[a] - 1);
    }
    // The corners and their range, written out here rather than shared with the fast path.
    double corners[8], lo = Infinity, hi = -Infinity, magnitude = 0.0;
    bool finite = true;
    for (int n = 0; n < 8; ++n)
    {
      corners[n] = typed.value(c[0] + (n & 1), c[1] + ((n >> 1) & 1), c[2] + (n >> 2));
      finite = finite && std::isfinite(corners[n]);
      lo = std::min(lo, corners[n]);
      hi = std::max(hi, corners[n]);
      magnitude = std::max(magnitude, std::fabs(corners[n]));
    }
    double best = Infinity;
    for (int k = 0; k < isoCount && finite; ++k) // a NaN or infinite corner makes the cell a hole
    {
      if (isoValues[k] < lo || isoValues[k] > hi)
      {
        continue;
      }
      // The rule of Exact (CellIntersection.h) and of VTK's contour filters: the surface bounds
      // the region at or above the iso-value, a value equal to it (up to rounding of the
      // corners' magnitude) being inside; faces and plateaus at the iso-value are hit from
      // below, decided, not "grazing".
      const double zero = 1e-12 * std::max(magnitude, std::fabs(isoValues[k]));
      CellSearch search{ corners, glm::dvec3(c[0], c[1], c[2]), ray, isoValues[k],
        1e-12 * (std::fabs(hi) + std::fabs(lo) + 1.0), zero, grazingDistance, 1e-9 / cellsPerT, MaxSubSegments };
      const double fa = search.f(ta);
      search.startsInside = search.inside(fa);
      const double t = search.search(ta, tb, fa, search.f(tb));
      firstTouch = std::min(firstTouch, search.firstTouch);
      if (t != -Infinity)
      {
        best = std::min(best, t);
      }
    }
    return best;
  }
};
} // namespace

ReferenceHit referenceFirstHit(const VolumeView& volume, const IndexRay& ray, const double* isoValues, int isoCount,
  double valueRange, double grazingFraction)
{
  ReferenceHit result;
  const CellBox cells = volume.cells();
  double t0 = ray.tMin, t1 = ray.tMax;
  if (isoCount <= 0 || !clipToCellBox(ray, cells, t0, t1))
  {
    return result;
  }
  const std::vector<double> crossings = gridCrossings(ray, t0, t1);
  const double cellsPerT = glm::length(ray.direction);
  // A "touch" right before the root is the root itself seen from a sub-segment that ends just
  // short of it; only touches clearly before the hit make a ray grazing.
  const double touchMargin = 1e-6 / cellsPerT;
  dispatchScalarType(volume.type,
    [&](auto tag)
    {
      const TypedVolume<decltype(tag)> typed(volume);
      PieceSearch<decltype(tag)> pieces{ typed, cells, ray, isoValues, isoCount, grazingFraction * valueRange,
        cellsPerT };
      for (std::size_t n = 0; n + 1 < crossings.size() && !result.found; ++n)
      {
        if (crossings[n + 1] > crossings[n])
        {
          result.t = pieces.firstCrossing(crossings[n], crossings[n + 1]);
          result.found = result.t < Infinity;
        }
      }
      result.grazing = pieces.firstTouch < (result.found ? result.t - touchMargin : Infinity);
    });
  return result;
}

} // namespace isokd
