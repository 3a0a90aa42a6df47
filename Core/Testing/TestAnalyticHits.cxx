// First hits on analytic volumes: closed-form distances (linear ramp), a sphere distance field
// and the Marschner–Lobb signal against the reference root finder.
#include "TestVolumes.h"

#include "isokd/AnalyticFields.h"
#include "isokd/Verification.h"
#include "kernels/ReferenceIntersector.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace
{
using namespace isokd;
using isokd::testing::Accelerated;
using isokd::testing::AllAccelerations;

/// Volume-box interval of a world ray (for the expected hit/miss of the ramp).
bool boxInterval(const VolumeView& v, const Ray& ray, double& t0, double& t1)
{
  const IndexRay r(ray, v);
  t0 = 0.0;
  t1 = Infinity;
  return clipToCellBox(r, v.cells(), t0, t1);
}

TEST(AnalyticHits, LinearRampClosedForm)
{
  // f(p) = g.p + c is reproduced exactly by trilinear interpolation, so along a ray the root is
  // t = (iso - c - g.o) / (g.d) whenever it lies inside the volume.
  const glm::dvec3 g(0.8, -0.3, 0.45);
  const double c = 0.2;
  const FloatVolume ramp = sampleField({ 12, 9, 7 }, glm::dvec3(-1.0, 2.0, 0.5), glm::dvec3(0.5, 0.25, 1.5),
    [&](const glm::dvec3& p) { return glm::dot(g, p) + c; });
  // Float samples of a linear field are not exactly linear: use double scalars instead.
  std::vector<double> exact(ramp.scalars.size());
  std::size_t n = 0;
  for (int k = 0; k < 7; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 12; ++i)
        exact[n++] = glm::dot(g, glm::dvec3(-1.0, 2.0, 0.5) + glm::dvec3(i, j, k) * glm::dvec3(0.5, 0.25, 1.5)) + c;
  VolumeView view = ramp.view;
  view.scalars = exact.data();
  view.type = ScalarType::Float64;
  const Accelerated volume(view, 2, 3);
  const std::vector<double> iso{ 1.1 };
  int hits = 0;
  for (std::int64_t r = 0; r < 2000; ++r)
  {
    const Ray ray = randomRayThroughVolume(view, 42, r);
    double t0, t1;
    ASSERT_TRUE(boxInterval(view, ray, t0, t1));
    const double tRoot = (iso[0] - c - glm::dot(g, ray.origin)) / glm::dot(g, ray.direction);
    const bool expectHit = tRoot >= t0 && tRoot <= t1;
    // Skip roots within rounding of the volume boundary, where hit/miss is a coin toss.
    if (std::fabs(tRoot - t0) < 1e-9 || std::fabs(tRoot - t1) < 1e-9)
    {
      continue;
    }
    hits += expectHit;
    for (IntersectionMethod m : { IntersectionMethod::Exact, IntersectionMethod::Neubauer, IntersectionMethod::Linear })
    {
      for (Acceleration a : AllAccelerations)
      {
        const Hit hit = volume.hit(ray, m, a, iso);
        ASSERT_EQ(hit.found, expectHit) << "ray " << r << " " << nameOf(m) << "/" << nameOf(a);
        if (expectHit)
        {
          ASSERT_NEAR(hit.t, tRoot, 1e-9) << "ray " << r << " " << nameOf(m);
        }
      }
    }
  }
  EXPECT_GT(hits, 300); // the iso-plane cuts through the middle of the box
}

/// Exact (every accelerator) against the reference: no hit/miss disagreement and distances
/// within 1e-4 voxel, apart from rays the reference flags as grazing.
void expectExactMatchesReference(const VolumeView& view, double iso, std::int64_t rays, std::uint64_t seed)
{
  const Accelerated volume(view);
  const double range = computeValueRange(view).width();
  const std::vector<double> isos{ iso };
  std::int64_t hits = 0, grazing = 0;
  for (std::int64_t r = 0; r < rays; ++r)
  {
    const Ray ray = randomRayThroughVolume(view, seed, r);
    const IndexRay indexRay(ray, view);
    const ReferenceHit reference = referenceFirstHit(view, indexRay, &iso, 1, range);
    grazing += reference.grazing;
    hits += reference.found;
    for (Acceleration a : AllAccelerations)
    {
      const Hit hit = volume.hit(ray, IntersectionMethod::Exact, a, isos);
      if (reference.grazing)
      {
        continue;
      }
      ASSERT_EQ(hit.found, reference.found) << "ray " << r << " " << nameOf(a);
      if (hit.found)
      {
        ASSERT_NEAR(hit.t * glm::length(indexRay.direction), reference.t * glm::length(indexRay.direction), 1e-4)
          << "ray " << r << " " << nameOf(a);
      }
    }
  }
  EXPECT_GT(hits, rays / 10);
  EXPECT_LT(grazing, rays / 100);
}

TEST(AnalyticHits, SphereDistanceField)
{
  const glm::dvec3 centre(0.1, -0.05, 0.02);
  const double radius = 0.6;
  const FloatVolume sphere = sphereDistanceVolume(48, centre, radius);
  expectExactMatchesReference(sphere.view, 0.0, 3000, 5);

  // Against the true sphere: the trilinear interpolant of a distance field is within
  // h^2 / (8 r) of it, far below the 0.05 voxel allowed here.
  const Accelerated volume(sphere.view);
  const double h = sphere.view.spacing.x;
  int checked = 0;
  for (std::int64_t r = 0; r < 3000; ++r)
  {
    const Ray ray = randomRayThroughVolume(sphere.view, 6, r);
    const glm::dvec3 oc = ray.origin - centre;
    const double b = glm::dot(oc, ray.direction), disc = b * b - (glm::dot(oc, oc) - radius * radius);
    const Hit hit = volume.hit(ray, IntersectionMethod::Exact, Acceleration::KdTree, { 0.0 });
    if (disc > 4 * h * radius) // clearly crossing (not near-tangent)
    {
      ++checked;
      ASSERT_TRUE(hit.found) << "ray " << r;
      EXPECT_NEAR(hit.t, -b - std::sqrt(disc), 0.05 * h) << "ray " << r;
    }
    else if (disc < -4 * h * radius)
    {
      EXPECT_FALSE(hit.found) << "ray " << r;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(AnalyticHits, MarschnerLobbAgainstReference)
{
  const FloatVolume ml = marschnerLobbVolume(41);
  expectExactMatchesReference(ml.view, 0.5, 3000, 9);
}

TEST(AnalyticHits, TorusDistanceFieldAgainstReference)
{
  const FloatVolume torus = torusDistanceVolume(40, 0.6, 0.25);
  expectExactMatchesReference(torus.view, 0.0, 2000, 3);
}

TEST(AnalyticHits, SurfaceLyingExactlyOnACellFace)
{
  // Integer data where a whole plane of points equals the iso-value: the surface is the face
  // x = 2 shared by two cells. Rounding makes f = +-1e-14 on both sides; Exact must still hit.
  isokd::testing::OwnedVolume<std::uint8_t> v({ 5, 4, 4 });
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i)
        v.at(i, j, k) = std::uint8_t(80 + 20 * i + ((i + j + k) % 2)); // plane x = 2 is all 120 or 121
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      v.at(2, j, k) = 120;
  const Accelerated volume(v.view, 1, 2);
  int hits = 0;
  for (std::int64_t r = 0; r < 3000; ++r)
  {
    Ray ray = randomRayThroughVolume(v.view, 77, r);
    if (ray.origin.x > 2.0)
    {
      continue; // from the low side the iso-value 120 is first reached on the face
    }
    double t0, t1;
    boxInterval(v.view, ray, t0, t1);
    const double tFace = (2.0 - ray.origin.x) / ray.direction.x;
    if (!(tFace > t0 + 1e-9 && tFace < t1 - 1e-9))
    {
      continue;
    }
    ++hits;
    for (Acceleration a : AllAccelerations)
    {
      const Hit hit = volume.hit(ray, IntersectionMethod::Exact, a, { 120.0 });
      ASSERT_TRUE(hit.found) << "ray " << r << " " << nameOf(a);
      ASSERT_NEAR(hit.t, tFace, 1e-9) << "ray " << r;
    }
  }
  EXPECT_GT(hits, 300);
}

TEST(AnalyticHits, ApproximateMethodsMissThinFeatures)
{
  // The Marschner-Lobb signal at low resolution has cells where the ray enters and leaves on
  // the same side of the iso-value: Linear misses some hits that Exact finds.
  const FloatVolume ml = marschnerLobbVolume(41);
  const Accelerated volume(ml.view);
  int exactOnly = 0;
  for (std::int64_t r = 0; r < 3000; ++r)
  {
    const Ray ray = randomRayThroughVolume(ml.view, 9, r);
    const Hit exact = volume.hit(ray, IntersectionMethod::Exact, Acceleration::KdTree, { 0.5 });
    const Hit linear = volume.hit(ray, IntersectionMethod::Linear, Acceleration::KdTree, { 0.5 });
    exactOnly += exact.found && (!linear.found || linear.t > exact.t + 1e-3);
    EXPECT_TRUE(!linear.found || exact.found) << "ray " << r << ": a sign change implies a root";
  }
  EXPECT_GT(exactOnly, 0);
}
} // namespace
