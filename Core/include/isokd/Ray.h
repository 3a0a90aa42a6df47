// Rays in world and in index space, and the slab test against axis-aligned boxes.
// Every traversal works in index space, where cell (i,j,k) is the unit cube [i,i+1]x[j,j+1]x
// [k,k+1]; the ray parameter t is the same as in world space (only origin and direction are
// rescaled), so hit distances need no conversion back.
#pragma once

#include "isokd/Volume.h"

#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace isokd
{

constexpr double Infinity = std::numeric_limits<double>::infinity();

/// A world-space ray R(t) = origin + t * direction, valid for t in [tMin, tMax].
struct Ray
{
  glm::dvec3 origin{ 0.0 };
  glm::dvec3 direction{ 0.0, 0.0, 1.0 };
  double tMin = 0.0;
  double tMax = Infinity;
};

/// World rays from t = 0 on, laid out by component for loops over many rays (a block of
/// pixels: RayGenerator::blockOfRaysIn fills them several at a time).
struct RaysByComponent
{
  static constexpr int MaxRays = 64;
  alignas(32) double origin[3][MaxRays], direction[3][MaxRays];

  /// Ray n, [0, +inf).
  __attribute__((always_inline)) Ray ray(int n) const
  {
    Ray r;
    for (int a = 0; a < 3; ++a)
    {
      r.origin[a] = origin[a][n];
      r.direction[a] = direction[a][n];
    }
    return r;
  }
  /// Sets ray n (its interval is [0, +inf)).
  void set(int n, const Ray& r)
  {
    for (int a = 0; a < 3; ++a)
    {
      origin[a][n] = r.origin[a];
      direction[a][n] = r.direction[a];
    }
  }
};

/// The same ray in the volume's index coordinates, with reciprocal direction for slab tests.
struct IndexRay
{
  glm::dvec3 origin;
  glm::dvec3 direction;
  glm::dvec3 inverseDirection;
  double tMin, tMax;

  IndexRay() = default;
  IndexRay(const Ray& ray, const VolumeView& volume)
    : IndexRay(ray, volume.origin, 1.0 / volume.spacing)
  {
  }
  /// The same with the reciprocal spacing precomputed (once per render instead of per ray).
  IndexRay(const Ray& ray, const glm::dvec3& volumeOrigin, const glm::dvec3& inverseSpacing)
    : origin((ray.origin - volumeOrigin) * inverseSpacing)
    , direction(ray.direction * inverseSpacing)
    , inverseDirection(1.0 / direction) // one packed division (1/0 gives inf, never a trap)
    , tMin(ray.tMin)
    , tMax(ray.tMax)
  {
    for (int a = 0; a < 3; ++a)
    {
      inverseDirection[a] = direction[a] != 0.0 ? inverseDirection[a] : Infinity; // +inf for -0 too
    }
  }
  glm::dvec3 at(double t) const { return origin + t * direction; }
  /// Finite origin, direction and tMin, and tMin <= tMax (tMax may be +inf): a ray that can
  /// be traced. Others (NaN from a degenerate camera or matrix) meet nothing.
  __attribute__((always_inline)) bool finite() const // inlined: checked per ray of every packet
  {
    return std::isfinite(origin.x) && std::isfinite(origin.y) && std::isfinite(origin.z) &&
      std::isfinite(direction.x) && std::isfinite(direction.y) && std::isfinite(direction.z) && std::isfinite(tMin) &&
      tMin <= tMax;
  }

  /// Parameter where the ray crosses the plane x_axis = position (±inf when parallel).
  double planeCrossing(int axis, double position) const
  {
    if (direction[axis] == 0.0)
    {
      return origin[axis] < position ? Infinity : -Infinity;
    }
    return (position - origin[axis]) * inverseDirection[axis];
  }
};

/// Slab test: clips [t0, t1] to the box [lo, hi] (index space). Returns false when empty.
inline bool clipToBox(const IndexRay& ray, const glm::dvec3& lo, const glm::dvec3& hi, double& t0, double& t1)
{
  for (int a = 0; a < 3; ++a)
  {
    if (ray.direction[a] == 0.0)
    {
      if (ray.origin[a] < lo[a] || ray.origin[a] > hi[a])
      {
        return false;
      }
      continue;
    }
    double tNear = (lo[a] - ray.origin[a]) * ray.inverseDirection[a];
    double tFar = (hi[a] - ray.origin[a]) * ray.inverseDirection[a];
    if (tNear > tFar)
    {
      std::swap(tNear, tFar);
    }
    t0 = std::max(t0, tNear);
    t1 = std::min(t1, tFar);
    if (t0 > t1)
    {
      return false;
    }
  }
  return true;
}

inline bool clipToCellBox(const IndexRay& ray, const CellBox& box, double& t0, double& t1)
{
  return clipToBox(
    ray, glm::dvec3(box.lo[0], box.lo[1], box.lo[2]), glm::dvec3(box.hi[0], box.hi[1], box.hi[2]), t0, t1);
}

} // namespace isokd
