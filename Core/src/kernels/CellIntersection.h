// Ray/cell intersection with the trilinear iso-surface of one cell: the four methods of the
// Schilling 2009, after Marmitt et al., "Fast and Accurate Ray-Voxel Intersection
// Techniques for Iso-Surface Ray Tracing", VMV 2004.
//
// Every method works on one cell in its unit coordinates: the ray enters at local point
// `a` (s = 0) and leaves at a + b (s = 1); corners c[i + 2j + 4k] hold the scalars at (i,j,k).
// A method returns the ray fraction s in [0,1] of the first hit, or a negative value for none.
#pragma once

#include "kernels/KernelIsa.h"

#include "isokd/Types.h"
#include "kernels/Lanes.h"

#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>

namespace isokd
{
inline namespace ISOKD_KERNEL_ISA
{

constexpr double NoHit = -1.0;

/// Trilinear interpolation at local point p ∈ [0,1]³ (weight p for corner index 1).
inline double trilinear(const double c[8], const glm::dvec3& p)
{
  const double x00 = c[0] + p.x * (c[1] - c[0]);
  const double x10 = c[2] + p.x * (c[3] - c[2]);
  const double x01 = c[4] + p.x * (c[5] - c[4]);
  const double x11 = c[6] + p.x * (c[7] - c[6]);
  const double y0 = x00 + p.y * (x10 - x00);
  const double y1 = x01 + p.y * (x11 - x01);
  return y0 + p.z * (y1 - y0);
}

} // namespace ISOKD_KERNEL_ISA
namespace detail
{
inline namespace ISOKD_KERNEL_ISA
{
/// Analytic gradient (dx, dy, dz) of the trilinear field at local (u, v, w), in local (index)
/// units, for one cell (V = double) or lanes of cells (V a vector type of Lanes.h): the same
/// operations in the same order either way.
template<class V>
__attribute__((always_inline)) inline void trilinearGradientOf(const V c[8], V u, V v, V w, V gradient[3])
{
  gradient[0] = (1.0 - v) * (1.0 - w) * (c[1] - c[0]) + v * (1.0 - w) * (c[3] - c[2]) + (1.0 - v) * w * (c[5] - c[4]) +
    v * w * (c[7] - c[6]);
  gradient[1] = (1.0 - u) * (1.0 - w) * (c[2] - c[0]) + u * (1.0 - w) * (c[3] - c[1]) + (1.0 - u) * w * (c[6] - c[4]) +
    u * w * (c[7] - c[5]);
  gradient[2] = (1.0 - u) * (1.0 - v) * (c[4] - c[0]) + u * (1.0 - v) * (c[5] - c[1]) + (1.0 - u) * v * (c[6] - c[2]) +
    u * v * (c[7] - c[3]);
}
} // namespace ISOKD_KERNEL_ISA
} // namespace detail
inline namespace ISOKD_KERNEL_ISA
{

/// Analytic gradient of the trilinear field at p, in local (index) units.
__attribute__((always_inline)) inline glm::dvec3 trilinearGradient(const double c[8], const glm::dvec3& p)
{
  double gradient[3];
  detail::trilinearGradientOf(c, p.x, p.y, p.z, gradient);
  return { gradient[0], gradient[1], gradient[2] };
}

} // namespace ISOKD_KERNEL_ISA
namespace detail
{
inline namespace ISOKD_KERNEL_ISA
{
// The lane versions are inlined into their callers (PacketCells.h), so GCC's note on passing
// vectors wider than the target's registers by value does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
/// Marmitt's coefficients A..D of ρ(a + s b) - iso = A s³ + B s² + C s + D, for one cell (V =
/// double) or for lanes of rays (V a vector type, PacketCells.h): the same operations in the
/// same order either way, so each lane's values are the scalar ones to the last bit.
///
/// ρ is interpolated one axis at a time along the ray, each factor linear in s (u = a.x + s b.x
/// and so on): along x each pair of corners gives a line, two lines along y a quadratic, two
/// quadratics along z the cubic (~60 operations, where expanding the eight corners' weights
/// takes ~95). The values at the entry are interpolated as (1 - u) c0 + u c1, which never
/// overflows, so D is finite for any finite corners (doubles near ±DBL_MAX included).
template<class V>
__attribute__((always_inline)) inline void cubicCoefficients(
  const V c[8], const V a[3], const V b[3], V iso, V& A, V& B, V& C, V& D)
{
  const V ua[2] = { 1.0 - a[0], a[0] }, ub[2] = { -b[0], b[0] };
  const V va[2] = { 1.0 - a[1], a[1] }, wa[2] = { 1.0 - a[2], a[2] };
  V q0[2], q1[2], q2[2]; // per z layer k: the quadratic q0 + q1 s + q2 s² along y
  for (int k = 0; k < 2; ++k)
  {
    V entry[2], change[2]; // per row j: the line along x, entry + change s
    for (int j = 0; j < 2; ++j)
    {
      const V c0 = c[2 * j + 4 * k], c1 = c[1 + 2 * j + 4 * k];
      entry[j] = ua[0] * c0 + ua[1] * c1;
      change[j] = ub[0] * c0 + ub[1] * c1;
    }
    const V entryAcross = entry[1] - entry[0], changeAcross = change[1] - change[0];
    q0[k] = va[0] * entry[0] + va[1] * entry[1];
    q1[k] = (change[0] + a[1] * changeAcross) + b[1] * entryAcross;
    q2[k] = b[1] * changeAcross;
  }
  const V across0 = q0[1] - q0[0], across1 = q1[1] - q1[0], across2 = q2[1] - q2[0];
  A = b[2] * across2;
  B = (q2[0] + a[2] * across2) + b[2] * across1;
  C = (q1[0] + a[2] * across1) + b[2] * across0;
  D = (wa[0] * q0[0] + wa[1] * q0[1]) - iso;
}

/// |v| as std::fabs gives it, for a double or for lanes (the sign bits cleared).
template<class V>
__attribute__((always_inline)) inline V magnitudeOf(V v)
{
  if constexpr (std::is_floating_point_v<V>)
  {
    return std::fabs(v);
  }
  else
  {
    using Bits = decltype(v < v);
    return V(Bits(v) & (Bits{} + 0x7fffffffffffffff));
  }
}

/// The exact method's rounding threshold of a cell, for one cell or for lanes: values within
/// `zero` = 1e-12 of the largest of |iso| and |corners| count as equal to the iso-value.
template<class V>
__attribute__((always_inline)) inline V roundingZero(const V c[8], V iso)
{
  V magnitude = magnitudeOf(iso);
  for (int k = 0; k < 8; ++k)
  {
    const V m = magnitudeOf(c[k]);
    magnitude = m > magnitude ? m : magnitude;
  }
  return 1e-12 * magnitude;
}

/// The exact method's step 0, for one cell or for lanes: the values the cubic takes on [0,1]
/// lie within its Bernstein coefficients (convex hull); true (all bits set in a lane) where all
/// of them are clear of the side threshold -zero (roundingZero) by a margin far above their
/// rounding: the ray stays on one side of the surface.
template<class V>
__attribute__((always_inline)) inline auto staysOnOneSide(V A, V B, V C, V D, V zero)
{
  // A third as a product, not a division (the lanes' slowest step): its rounding is far within
  // the margin.
  constexpr double third = 1.0 / 3.0;
  const V b0 = D, b1 = D + C * third, b2 = D + (2.0 * C + B) * third, b3 = A + B + C + D;
  // std::min(x, y) is y < x ? y : x and std::max(x, y) is x < y ? y : x.
  const V low01 = b1 < b0 ? b1 : b0, low23 = b3 < b2 ? b3 : b2;
  const V high01 = b0 < b1 ? b1 : b0, high23 = b2 < b3 ? b3 : b2;
  const V lowest = low23 < low01 ? low23 : low01, highest = high01 < high23 ? high23 : high01;
  const V margin = 1e-9 * (magnitudeOf(A) + magnitudeOf(B) + magnitudeOf(C) + magnitudeOf(D)) + zero;
  return (lowest > -zero + margin) | (highest < -zero - margin);
}
#pragma GCC diagnostic pop
} // namespace ISOKD_KERNEL_ISA
} // namespace detail
inline namespace ISOKD_KERNEL_ISA
{

/// ρ(a + s b) - iso as the cubic A s³ + B s² + C s + D (Marmitt et al., eq. for A..D).
struct CubicAlongRay
{
  double A, B, C, D;

  CubicAlongRay(double a, double b, double c, double d)
    : A(a)
    , B(b)
    , C(c)
    , D(d)
  {
  }
  CubicAlongRay(const double c[8], const glm::dvec3& a, const glm::dvec3& b, double iso)
  {
    const double as[3] = { a.x, a.y, a.z }, bs[3] = { b.x, b.y, b.z };
    detail::cubicCoefficients(c, as, bs, iso, A, B, C, D);
  }
  double operator()(double s) const { return ((A * s + B) * s + C) * s + D; }
};

/// Refines the single root of the cubic f in [s0, s1] (f0, f1 of opposite sign; f monotone
/// there) by Newton steps kept inside the shrinking bracket, a secant step wherever Newton
/// would leave it, until the bracket is below 1e-10 of the cell segment, Newton's point is
/// predicted within 1e-12 of the root, a step is below 1e-7 (the root a Newton step that short
/// lands on is off by about the step squared: a simple root converges quadratically; a double
/// root, linearly, is off by about the step, still far below the 1e-4 voxel the tests demand)
/// or 24 steps.
inline double refineBracketedRoot(const CubicAlongRay& f, double s0, double s1, double f0, double f1, int maxSteps = 24)
{
  double s = s0 + (s1 - s0) * (f0 / (f0 - f1));
  for (int step = 0; step < maxSteps; ++step)
  {
    s = s < s0 ? s0 : (s > s1 ? s1 : s); // finite here: a ternary clamp inlines, std::fmin/fmax do not
    const double fs = f(s);
    if (fs == 0.0)
    {
      return s;
    }
    if ((fs < 0.0) == (f0 < 0.0))
    {
      s0 = s;
      f0 = fs;
    }
    else
    {
      s1 = s;
      f1 = fs;
    }
    if (s1 - s0 <= 1e-10)
    {
      break;
    }
    const double slope = (3.0 * f.A * s + 2.0 * f.B) * s + f.C;
    const double change = fs / slope, newton = s - change;
    const bool inside = newton > s0 && newton < s1;
    // Newton's point is off the root by about |f'' / (2 f')| change² (quadratic convergence):
    // done once that is below 1e-12, which saves the evaluation that would only confirm it.
    const double curvature = 6.0 * f.A * s + 2.0 * f.B;
    if (inside && std::fabs(curvature) * (change * change) <= 2e-12 * std::fabs(slope))
    {
      return newton;
    }
    const double next = inside ? newton : s0 + (s1 - s0) * (f0 / (f0 - f1));
    if (std::fabs(next - s) <= 1e-7)
    {
      return next;
    }
    s = next;
  }
  return s0 + (s1 - s0) * (f0 / (f0 - f1));
}

/// Steps 1-3 of the exact method for the cubic f of a cell along a chord, which step 0 did not
/// reject (`zero`: the cell's detail::roundingZero): the first root between the cubic's
/// extrema, refined; NoHit when none.
inline double firstRootOfCubic(const CubicAlongRay& f, double zero)
{
  // Step 1: extrema of f inside (0,1) are the roots of f' = 3A s² + 2B s + C.
  double split[4] = { 0.0, 0.0, 0.0, 1.0 };
  int n = 1;
  const double qa = 3.0 * f.A, qb = 2.0 * f.B, qc = f.C;
  const double scale = std::fabs(qa) + std::fabs(qb) + std::fabs(qc);
  // f' = C (1-s)² + (C + B) 2s(1-s) + (3A + 2B + C) s² in Bernstein form: with all three of one
  // sign (by a margin) it has no root in [0,1], and f is monotone there (most hits).
  const double q0 = qc, q1 = qc + f.B, q2 = qa + qb + qc, clear = 1e-9 * scale;
  const bool monotone = (q0 > clear && q1 > clear && q2 > clear) || (q0 < -clear && q1 < -clear && q2 < -clear);
  if (!monotone && std::fabs(qa) > 1e-12 * scale)
  {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc > 0.0)
    {
      // Numerically stable quadratic roots.
      const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
      double r0 = q / qa, r1 = q != 0.0 ? qc / q : r0;
      if (r0 > r1)
      {
        std::swap(r0, r1);
      }
      if (r0 > 0.0 && r0 < 1.0)
      {
        split[n++] = r0;
      }
      if (r1 > 0.0 && r1 < 1.0 && r1 != r0)
      {
        split[n++] = r1;
      }
    }
  }
  else if (!monotone && std::fabs(qb) > 1e-12 * scale)
  {
    const double r = -qc / qb;
    if (r > 0.0 && r < 1.0)
    {
      split[n++] = r;
    }
  }
  split[n] = 1.0;
  // Step 2: walk the monotone segments front to back; the first change of side holds the hit.
  // The surface is the boundary of the region where the field is at or above the iso-value,
  // as in VTK's contour filters (vtkFlyingEdges3D, vtkMarchingCubes count a point equal to the
  // iso-value as inside), with values within rounding of the iso-value counting as equal: a
  // face or plateau at the iso-value is hit where the ray enters it from below the iso-value
  // (or leaves it downwards), not when the field only touches the iso-value from above.
  // f(0) and f(1) without Horner's products: f(0) = D (the coefficients are finite here: the
  // corners and iso-value are), f(1) = ((A + B) + C) + D, as Horner's at 1 to the last bit.
  double f0 = f.D;
  const double atEnd = ((f.A + f.B) + f.C) + f.D;
  const bool startsInside = f0 >= -zero;
  for (int segment = 0; segment < n; ++segment)
  {
    const double s0 = split[segment], s1 = split[segment + 1];
    const double f1 = segment + 1 == n ? atEnd : f(s1);
    if ((f1 >= -zero) != startsInside)
    {
      // The side changes in this monotone segment: at a value equal to the iso-value, or at
      // the one root between a value below and one above (step 3: repeated linear interpolation).
      if (std::fabs(f0) <= zero)
      {
        return s0;
      }
      if (std::fabs(f1) <= zero)
      {
        return s1;
      }
      return refineBracketedRoot(f, s0, s1, f0, f1);
    }
    f0 = f1;
  }
  return NoHit;
}

/// Exact method: isolate the first root of the cubic between its extrema, then refine.
inline double intersectExact(const double c[8], const glm::dvec3& a, const glm::dvec3& b, double iso)
{
  const CubicAlongRay f(c, a, b, iso);
  // Step 0: most cells the ray passes hold the iso-value somewhere but not along the ray; they
  // are rejected without the extrema and segments.
  const double zero = detail::roundingZero(c, iso);
  if (detail::staysOnOneSide(f.A, f.B, f.C, f.D, zero))
  {
    return NoHit;
  }
  return firstRootOfCubic(f, zero);
}

/// Linear method: the ray's entry and exit values must straddle the iso-value.
inline double intersectLinear(const double c[8], const glm::dvec3& a, const glm::dvec3& b, double iso)
{
  const double fIn = trilinear(c, a) - iso;
  const double fOut = trilinear(c, a + b) - iso;
  if (fIn == 0.0)
  {
    return 0.0;
  }
  if ((fIn < 0.0) == (fOut < 0.0) && fOut != 0.0)
  {
    return NoHit;
  }
  return fIn / (fIn - fOut);
}

/// Neubauer's method: three steps of repeated linear interpolation between entry and exit.
inline double intersectNeubauer(const double c[8], const glm::dvec3& a, const glm::dvec3& b, double iso)
{
  double s0 = 0.0, s1 = 1.0;
  double f0 = trilinear(c, a) - iso;
  double f1 = trilinear(c, a + b) - iso;
  if (f0 == 0.0)
  {
    return 0.0;
  }
  if ((f0 < 0.0) == (f1 < 0.0) && f1 != 0.0)
  {
    return NoHit;
  }
  for (int step = 0; step < 3; ++step)
  {
    const double s = s0 + (s1 - s0) * (f0 / (f0 - f1));
    const double fs = trilinear(c, a + s * b) - iso;
    if (fs == 0.0)
    {
      return s; // on the root: going on would interpolate between two zeros (0/0)
    }
    if ((fs < 0.0) == (f0 < 0.0))
    {
      s0 = s;
      f0 = fs;
    }
    else
    {
      s1 = s;
      f1 = fs;
    }
  }
  return f0 == f1 ? s0 : s0 + (s1 - s0) * (f0 / (f0 - f1));
}

/// Dispatches to one method. The caller has already checked that the corner range holds iso.
inline double intersectCell(
  IntersectionMethod method, const double c[8], const glm::dvec3& a, const glm::dvec3& b, double iso)
{
  switch (method)
  {
    case IntersectionMethod::Exact:
      return intersectExact(c, a, b, iso);
    case IntersectionMethod::Neubauer:
      return intersectNeubauer(c, a, b, iso);
    case IntersectionMethod::Linear:
      return intersectLinear(c, a, b, iso);
    case IntersectionMethod::Midpoint:
      return 0.5;
  }
  return NoHit;
}

} // namespace ISOKD_KERNEL_ISA
} // namespace isokd
