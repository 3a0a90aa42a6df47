// Single-cell tests of the four intersection methods, including the talk's failure cases.
#include "kernels/CellIntersection.h"
#include "kernels/CubicRootsInLanes.h"
#include "kernels/ReferenceIntersector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace
{
using isokd::IntersectionMethod;

/// Corners whose trilinear field along the main diagonal (0,0,0)->(1,1,1) is the cubic
/// p0 + p1 s + p2 s^2 + p3 s^3: along the diagonal the trilinear field is the Bernstein form
/// c0 (1-s)^3 + (c1+c2+c4) s (1-s)^2 + (c3+c5+c6) s^2 (1-s) + c7 s^3.
void cornersForDiagonalCubic(double p0, double p1, double p2, double p3, double c[8])
{
  const double b0 = p0, b1 = p0 + p1 / 3.0, b2 = p0 + 2.0 * p1 / 3.0 + p2 / 3.0, b3 = p0 + p1 + p2 + p3;
  c[0] = b0;
  c[1] = c[2] = c[4] = b1;
  c[3] = c[5] = c[6] = b2;
  c[7] = b3;
}

/// Cubic with the given roots, leading coefficient `lead`, as power-basis coefficients.
void cubicFromRoots(double r0, double r1, double r2, double lead, double c[8])
{
  const double p3 = lead, p2 = -lead * (r0 + r1 + r2), p1 = lead * (r0 * r1 + r0 * r2 + r1 * r2),
               p0 = -lead * r0 * r1 * r2;
  cornersForDiagonalCubic(p0, p1, p2, p3, c);
}

const glm::dvec3 diagonalStart(0.0), diagonal(1.0);

TEST(CellIntersection, CubicCoefficientsReproduceTrilinearField)
{
  const double c[8] = { 0.3, -1.2, 2.5, 0.7, -0.4, 1.9, 0.05, -2.2 };
  const glm::dvec3 a(0.1, 0.8, 0.35), b(0.75, -0.6, 0.5);
  const isokd::CubicAlongRay f(c, a, b, 0.25);
  for (double s = 0.0; s <= 1.0; s += 0.125)
  {
    EXPECT_NEAR(f(s), isokd::trilinear(c, a + s * b) - 0.25, 1e-14) << "s = " << s;
  }
}

TEST(CellIntersection, GradientMatchesFiniteDifferences)
{
  const double c[8] = { 0.3, -1.2, 2.5, 0.7, -0.4, 1.9, 0.05, -2.2 };
  const glm::dvec3 p(0.3, 0.6, 0.2);
  const glm::dvec3 g = isokd::trilinearGradient(c, p);
  const double h = 1e-6;
  for (int a = 0; a < 3; ++a)
  {
    glm::dvec3 e(0.0);
    e[a] = h;
    EXPECT_NEAR(g[a], (isokd::trilinear(c, p + e) - isokd::trilinear(c, p - e)) / (2 * h), 1e-8);
  }
}

TEST(CellIntersection, LinearFieldEveryMethodButMidpointIsExact)
{
  // f = 2x + y - z: trilinear interpolation of a linear field is the field itself.
  double c[8];
  for (int n = 0; n < 8; ++n)
  {
    c[n] = 2.0 * (n & 1) + ((n >> 1) & 1) - ((n >> 2) & 1);
  }
  const glm::dvec3 a(0.0, 0.2, 0.9), b(1.0, 0.5, -0.8);
  const double iso = 0.7;
  // f(a + s b) = (0.2 - 0.9) + s (2 + 0.5 + 0.8) = -0.7 + 3.3 s
  const double expected = 1.4 / 3.3;
  for (IntersectionMethod m : { IntersectionMethod::Exact, IntersectionMethod::Neubauer, IntersectionMethod::Linear })
  {
    EXPECT_NEAR(isokd::intersectCell(m, c, a, b, iso), expected, 1e-12) << isokd::nameOf(m);
  }
  EXPECT_EQ(isokd::intersectCell(IntersectionMethod::Midpoint, c, a, b, iso), 0.5);
}

TEST(CellIntersection, TwoRootsWithBothEndsOnOneSide)
{
  // c0 = c7 = 1, the others -1: f(s) = 1 - 6s + 6s^2 on the diagonal, positive at both ends,
  // negative in the middle; the first root is 1/2 - sqrt(3)/6.
  double c[8] = { 1, -1, -1, -1, -1, -1, -1, 1 };
  const double firstRoot = 0.5 - std::sqrt(3.0) / 6.0;
  EXPECT_EQ(isokd::intersectLinear(c, diagonalStart, diagonal, 0.0), isokd::NoHit);
  EXPECT_EQ(isokd::intersectNeubauer(c, diagonalStart, diagonal, 0.0), isokd::NoHit);
  EXPECT_NEAR(isokd::intersectExact(c, diagonalStart, diagonal, 0.0), firstRoot, 1e-12);
}

TEST(CellIntersection, ThreeRootsNeubauerFindsAWrongOne)
{
  // Roots at 0.1, 0.2 and 0.95; f(0) < 0 < f(1). The regula falsi steps of Neubauer's method
  // start from the whole segment and end near a root other than the first.
  double c[8];
  cubicFromRoots(0.1, 0.2, 0.95, 1.0, c);
  const double exact = isokd::intersectExact(c, diagonalStart, diagonal, 0.0);
  const double neubauer = isokd::intersectNeubauer(c, diagonalStart, diagonal, 0.0);
  EXPECT_NEAR(exact, 0.1, 1e-12);
  EXPECT_GT(std::fabs(neubauer - 0.1), 0.05) << "Neubauer returned " << neubauer;
  EXPECT_NE(neubauer, isokd::NoHit);
}

TEST(CellIntersection, ExactFindsTheFirstOfThreeRootsInEveryOrder)
{
  const double roots[][3] = { { 0.05, 0.5, 0.95 }, { 0.3, 0.31, 0.9 }, { 0.7, 0.8, 0.9 }, { 0.2, 0.4, 0.6 } };
  for (const auto& r : roots)
  {
    for (double lead : { 1.0, -1.0, 40.0 })
    {
      double c[8];
      cubicFromRoots(r[0], r[1], r[2], lead, c);
      EXPECT_NEAR(isokd::intersectExact(c, diagonalStart, diagonal, 0.0), r[0], 1e-10)
        << r[0] << " " << r[1] << " " << r[2] << " lead " << lead;
    }
  }
}

TEST(CellIntersection, DoubleRootTouchAndMissAreDistinguished)
{
  // (s - 0.4)^2 (s - 2) touches zero at 0.4 without a sign change: f'' extremum split exposes it
  // only when the extremum value is exactly zero, so the exact method reports the touch point
  // or no hit; shifting the iso-value slightly below the touch must miss.
  double c[8];
  cubicFromRoots(0.4, 0.4, 2.0, -1.0, c); // -(s-0.4)^2 (s-2) >= 0 on [0,1]
  EXPECT_EQ(isokd::intersectExact(c, diagonalStart, diagonal, -1e-3), isokd::NoHit);
  EXPECT_NEAR(isokd::intersectExact(c, diagonalStart, diagonal, 1e-3), 0.4 - std::sqrt(1e-3 / 1.6), 1e-3);
  // The touch itself, from above: the field never goes below the iso-value, so (as in VTK's
  // contour filters, where a value equal to the iso-value is inside) there is no surface.
  EXPECT_EQ(isokd::intersectExact(c, diagonalStart, diagonal, 0.0), isokd::NoHit);
  // The same touch from below is a point of the surface.
  cubicFromRoots(0.4, 0.4, 2.0, 1.0, c); // (s-0.4)^2 (s-2) <= 0 on [0,1]
  EXPECT_NEAR(isokd::intersectExact(c, diagonalStart, diagonal, 0.0), 0.4, 1e-9);
}

/// The reference root finder on the one-cell volume of corners `c`, along the main diagonal
/// from (-0.5,-0.5,-0.5) (so the cell's s is t - 0.5).
isokd::ReferenceHit referenceAlongDiagonal(const double c[8], double iso)
{
  static double scalars[8];
  for (int n = 0; n < 8; ++n)
  {
    scalars[n] = c[n];
  }
  isokd::VolumeView volume;
  volume.scalars = scalars;
  volume.type = isokd::ScalarType::Float64;
  volume.dimensions = { 2, 2, 2 };
  isokd::Ray ray;
  ray.origin = glm::dvec3(-0.5);
  ray.direction = glm::dvec3(1.0);
  return isokd::referenceFirstHit(volume, isokd::IndexRay(ray, volume), &iso, 1, 2.0);
}

TEST(ReferenceIntersector, KnownAnswersTouchTangentRootsCornersAndFaces)
{
  double c[8];
  cubicFromRoots(0.4, 0.4, 2.0, -1.0, c); // -(s-0.4)^2 (s-2): touches 0 at s = 0.4 from above
  const isokd::ReferenceHit touch = referenceAlongDiagonal(c, 0.0);
  EXPECT_FALSE(touch.found); // at or above the iso-value all along: inside, no surface
  EXPECT_EQ(isokd::intersectExact(c, diagonalStart, diagonal, 0.0), isokd::NoHit);
  const isokd::ReferenceHit above = referenceAlongDiagonal(c, -1e-8); // passes 1e-8 above: a clear miss
  EXPECT_FALSE(above.found);
  EXPECT_FALSE(above.grazing);
  EXPECT_EQ(isokd::intersectExact(c, diagonalStart, diagonal, -1e-8), isokd::NoHit);
  double below[8];
  cubicFromRoots(0.4, 0.4, 2.0, 1.0, below); // the touch from below: a point of the surface...
  const isokd::ReferenceHit fromBelow = referenceAlongDiagonal(below, 0.0);
  ASSERT_TRUE(fromBelow.found);
  EXPECT_NEAR(fromBelow.t, 0.9, 1e-6);
  // A decided hit, but the field approaches the iso-value quadratically: an iso-value higher by
  // 1e-6 of the range would miss, so the ray is (honestly) flagged as grazing.
  EXPECT_TRUE(fromBelow.grazing);
  const isokd::ReferenceHit two = referenceAlongDiagonal(c, 1e-3); // two roots around the touch
  ASSERT_TRUE(two.found);
  EXPECT_NEAR(two.t - 0.5, isokd::intersectExact(c, diagonalStart, diagonal, 1e-3), 1e-8);
  EXPECT_NEAR(two.t, 0.5 + 0.4 - std::sqrt(1e-3 / 1.625), 1e-4); // (s-0.4)^2 (2-s) = 1e-3
  EXPECT_FALSE(two.grazing);
  // Three simple roots: the first.
  cubicFromRoots(0.2, 0.5, 0.8, 1.0, c);
  const isokd::ReferenceHit three = referenceAlongDiagonal(c, 0.0);
  ASSERT_TRUE(three.found);
  EXPECT_NEAR(three.t, 0.7, 1e-8);
  EXPECT_FALSE(three.grazing);
  // A root exactly at the corner the ray enters through (s = 0), and at the far corner (s = 1),
  // with the corner values exactly the iso-value (f < 0 in between).
  cubicFromRoots(0.0, 1.7, 2.5, -1.0, c); // -s(s-1.7)(s-2.5) < 0 on (0, 1]
  c[0] = 0.0;
  EXPECT_NEAR(referenceAlongDiagonal(c, 0.0).t, 0.5, 1e-12);
  EXPECT_EQ(isokd::intersectExact(c, diagonalStart, diagonal, 0.0), 0.0);
  cubicFromRoots(1.0, 1.7, 2.5, 1.0, c); // (s-1)(s-1.7)(s-2.5) < 0 on [0, 1)
  c[7] = 0.0;
  EXPECT_NEAR(referenceAlongDiagonal(c, 0.0).t, 1.5, 1e-8);
  EXPECT_NEAR(isokd::intersectExact(c, diagonalStart, diagonal, 0.0), 1.0, 1e-9);
}

TEST(CellIntersection, HitAtEntryPoint)
{
  // Entering at a corner equal to the iso-value into values below it: the surface is there.
  const double below[8] = { 0.5, 0, 0, 0, 0, 0, 0, 0 };
  EXPECT_EQ(isokd::intersectExact(below, diagonalStart, diagonal, 0.5), 0.0);
  // Into values above it: inside all along, no surface (Linear and Neubauer, approximations
  // that only look at the ends, report the entry point).
  double c[8] = { 0.5, 1, 1, 1, 1, 1, 1, 1 };
  EXPECT_EQ(isokd::intersectExact(c, diagonalStart, diagonal, 0.5), isokd::NoHit);
  EXPECT_EQ(isokd::intersectLinear(c, diagonalStart, diagonal, 0.5), 0.0);
  EXPECT_EQ(isokd::intersectNeubauer(c, diagonalStart, diagonal, 0.5), 0.0);
}

} // namespace

namespace
{
template<class L>
class RootsInLanes : public ::testing::Test
{
};
using LaneWidths = ::testing::Types<isokd::detail::Lanes2, isokd::detail::Lanes4>;
TYPED_TEST_SUITE(RootsInLanes, LaneWidths);

// firstRootsOfCubicsIn against firstRootOfCubic, bit for bit, lane by lane: the cubics of random
// cells and chords (most monotone, many not), cubics with chosen roots (simple, double, at the
// ends, outside), ends exactly at the iso-value and linear and constant ones.
TYPED_TEST(RootsInLanes, EachLaneGetsTheScalarRoot)
{
  using L = TypeParam;
  using Values = typename L::Values;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  struct Case
  {
    isokd::CubicAlongRay f;
    double zero;
  };
  std::vector<Case> cases;
  for (int n = 0; n < 40000; ++n)
  {
    double c[8];
    glm::dvec3 a, b;
    const double iso = 0.5;
    const int kind = n % 4;
    if (kind < 2)
    {
      for (double& corner : c)
      {
        corner = unit(rng);
      }
      a = glm::dvec3(unit(rng), unit(rng), unit(rng));
      b = glm::dvec3(unit(rng), unit(rng), unit(rng)) - a;
    }
    else
    {
      // Roots spread over and around [0, 1], some repeated (touching), on the diagonal.
      const double r0 = kind == 2 ? 0.25 * int(unit(rng) * 5) : unit(rng) * 1.6 - 0.3;
      const double r1 = unit(rng) < 0.2 ? r0 : unit(rng) * 1.6 - 0.3, r2 = unit(rng) * 3.0 - 1.0;
      cubicFromRoots(r0, r1, r2, unit(rng) < 0.5 ? -2.0 : 3.0, c);
      for (double& corner : c)
      {
        corner += iso;
      }
      a = diagonalStart;
      b = diagonal;
    }
    const isokd::CubicAlongRay f(c, a, b, iso);
    cases.push_back({ f, isokd::detail::roundingZero(c, iso) });
  }
  // Exact zeros at the ends, a linear and a constant cubic, a root at a Newton step's exact zero.
  for (const auto& [A, B, C, D] : { std::array<double, 4>{ 0.0, 0.0, 1.0, 0.0 }, { 0.0, 0.0, -1.0, 1.0 },
         { 1.0, -1.0, 0.5, -0.5 }, { 0.0, 0.0, 2.0, -1.0 }, { 0.0, 0.0, 0.0, 1e-13 }, { 0.0, 1.0, -0.5, 0.0625 },
         { 1.0, -1.5, 0.75, -0.125 }, { 0.0, 0.0, 1.0, -0.5 } })
  {
    cases.push_back({ isokd::CubicAlongRay(A, B, C, D), 1e-12 });
  }
  int hits = 0, misses = 0;
  for (std::size_t n = 0; n < cases.size(); n += L::count)
  {
    Values A, B, C, D, zero;
    typename L::LaneMask wanted;
    for (int lane = 0; lane < L::count; ++lane)
    {
      const Case& k = cases[std::min(n + lane, cases.size() - 1)];
      A[lane] = k.f.A;
      B[lane] = k.f.B;
      C[lane] = k.f.C;
      D[lane] = k.f.D;
      zero[lane] = k.zero;
      wanted[lane] = n + lane < cases.size() && unit(rng) < 0.9 ? -1 : 0;
    }
    const Values roots = isokd::detail::firstRootsOfCubicsIn<L>(A, B, C, D, zero, wanted);
    for (int lane = 0; lane < L::count; ++lane)
    {
      if (!wanted[lane])
      {
        continue;
      }
      const Case& k = cases[n + lane];
      const double expected = isokd::firstRootOfCubic(k.f, k.zero), got = roots[lane];
      ASSERT_EQ(0, std::memcmp(&expected, &got, sizeof got))
        << "case " << n + lane << ": " << expected << " vs " << got << " for " << k.f.A << " " << k.f.B << " " << k.f.C
        << " " << k.f.D;
      (expected >= 0.0 ? hits : misses) += 1;
    }
  }
  EXPECT_GT(hits, 10000);
  EXPECT_GT(misses, 5000);
}
} // namespace

// Found by the cell-intersection fuzzer: Neubauer's first step lands exactly on a root at the
// segment's end (values ~1e-38 down to 0); the next step divided 0 by 0 and returned NaN.
TEST(CellIntersection, NeubauerStopsOnAnExactRoot)
{
  const float f[8] = { 0.0f, 1.0f, 0.0f, 0.0f, 5.95782781324968e-39f, 1.7586497514255317e-38f, 5.923389502190433e-39f,
    1.7701291884452806e-38f };
  double c[8];
  for (int n = 0; n < 8; ++n)
  {
    c[n] = f[n];
  }
  const glm::dvec3 a(0.0, 24576 / 65535.0, 20000 / 65535.0), b = -a;
  EXPECT_EQ(isokd::intersectNeubauer(c, a, b, 0.0), 1.0);
  EXPECT_EQ(isokd::intersectLinear(c, a, b, 0.0), 1.0);
}
