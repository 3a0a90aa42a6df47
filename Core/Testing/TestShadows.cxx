// Shadows and ambient occlusion (Shading::shadows, ambientOcclusionSamples): what reaches a hit
// on the exact surface, against closed forms on distance fields of spheres and a plane, and the
// secondary rays against the primary traversal.
#include "isokd/AnalyticFields.h"
#include "isokd/Picking.h"
#include "isokd/RayCaster.h"
#include "kernels/Occlusion.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
using namespace isokd;

const glm::dvec3 LightDirection = glm::normalize(glm::dvec3(0.3, 0.45, 1.0));

/// Two spheres of radius 0.3 on [-1, 1]^3, B behind A as seen from the light.
FloatVolume twoSpheres()
{
  const glm::dvec3 a = 0.25 * LightDirection, b = -0.45 * LightDirection;
  return sampleField({ 56, 56, 56 }, glm::dvec3(-1.0), glm::dvec3(2.0 / 55.0),
    [&](const glm::dvec3& p) { return std::min(glm::length(p - a), glm::length(p - b)) - 0.3; });
}

Camera sideCamera()
{
  Camera camera;
  camera.position = glm::dvec3(3.5, -0.6, 0.9);
  camera.focalPoint = glm::dvec3(0.0);
  camera.viewAngle = 35.0;
  return camera;
}

RenderSettings lit(bool shadows, double diffuse = 0.7, double specular = 0.3)
{
  RenderSettings s;
  s.width = 96;
  s.height = 80;
  s.surfaces = { IsoSurface{ 0.0, glm::dvec3(0.9, 0.8, 0.7), 1.0 } };
  s.shading.diffuse = diffuse;
  s.shading.specular = specular;
  Light light;
  light.direction = LightDirection;
  s.shading.lights = { light };
  s.shading.shadows = shadows;
  return s;
}

TEST(Shadows, ConvexSurfaceCastsNoShadowOnItself)
{
  // No acne: a sphere lit from any side is the same picture with and without shadows.
  const FloatVolume sphere = sphereDistanceVolume(48, glm::dvec3(0.0), 0.6);
  const KdTree tree(sphere.view, KdTreeOptions{});
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  const RenderResult plain = render(sphere.view, accelerator, sideCamera(), lit(false));
  const RenderResult shadowed = render(sphere.view, accelerator, sideCamera(), lit(true));
  EXPECT_GT(shadowed.statistics.hits, 1000);
  EXPECT_GT(shadowed.statistics.counters.occlusionRays, 500);
  EXPECT_GT(shadowed.statistics.counters.occlusionIntersectCalls, 0);
  EXPECT_EQ(plain.statistics.counters.occlusionRays, 0);
  EXPECT_EQ(plain.image.rgba, shadowed.image.rgba);
}

TEST(Shadows, TheHeadlightOfAnOrthographicViewCastsNoShadow)
{
  // The default headlight shines along the rays: nothing lies between a first hit and it.
  const FloatVolume ml = marschnerLobbVolume(41);
  const KdTree tree(ml.view, KdTreeOptions{});
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  Camera camera;
  camera.resetToBounds(ml.view.boundsMin(), ml.view.boundsMax());
  camera.elevation(35);
  camera.azimuth(20);
  camera.orthogonalizeViewUp();
  camera.parallelProjection = true;
  RenderSettings settings = lit(false);
  settings.surfaces[0].value = 0.5;
  settings.shading.lights.clear();
  const RenderResult plain = render(ml.view, accelerator, camera, settings);
  settings.shading.shadows = true;
  const RenderResult shadowed = render(ml.view, accelerator, camera, settings);
  EXPECT_GT(shadowed.statistics.counters.occlusionRays, 1000);
  EXPECT_EQ(plain.image.rgba, shadowed.image.rgba);
}

TEST(AmbientOcclusion, AConvexSphereIsNotOccluded)
{
  const FloatVolume sphere = sphereDistanceVolume(48, glm::dvec3(0.0), 0.6);
  const KdTree tree(sphere.view, KdTreeOptions{});
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  RenderSettings settings = lit(false);
  const RenderResult plain = render(sphere.view, accelerator, sideCamera(), settings);
  settings.shading.ambientOcclusionSamples = 16;
  settings.shading.ambientOcclusionRadius = 2.0; // longer than the sphere: only its own surface could occlude
  const RenderResult occluded = render(sphere.view, accelerator, sideCamera(), settings);
  EXPECT_EQ(occluded.statistics.counters.occlusionRays, 16 * occluded.statistics.hits);
  EXPECT_EQ(plain.image.rgba, occluded.image.rgba);
}

TEST(Shadows, ASphereShadowsTheOneBehindItExactlyWhereItsShadowFalls)
{
  const FloatVolume spheres = twoSpheres();
  const KdTree tree(spheres.view, KdTreeOptions{});
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  const Camera camera = sideCamera();
  const RenderSettings settings = lit(true);
  const RenderResult plain = render(spheres.view, accelerator, camera, lit(false));
  const RenderResult shadowed = render(spheres.view, accelerator, camera, settings);
  const RenderResult ambientOnly = render(spheres.view, accelerator, camera, lit(false, 0.0, 0.0));
  const glm::dvec3 a = 0.25 * LightDirection;
  int inShadow = 0, inLight = 0;
  for (int y = 0; y < settings.height; ++y)
  {
    for (int x = 0; x < settings.width; ++x)
    {
      const PickedPoint p = pickFirstHit(spheres.view, accelerator, camera, settings, x + 0.5, y + 0.5);
      if (!p.hit || glm::dot(p.normal, LightDirection) < 0.1)
      {
        continue;
      }
      // The ray towards the light passes sphere A's centre at this distance (behind the point only).
      const glm::dvec3 toA = a - p.position;
      const double along = glm::dot(toA, LightDirection);
      const double miss = glm::length(toA - along * LightDirection);
      const std::size_t pixel = std::size_t(y) * settings.width + x;
      const auto rgbOf = [&](const RenderResult& r)
      { return std::vector<std::uint8_t>(&r.image.rgba[4 * pixel], &r.image.rgba[4 * pixel + 4]); };
      if (along > 0.0 && miss < 0.3 - 0.03)
      {
        ++inShadow;
        EXPECT_EQ(rgbOf(shadowed), rgbOf(ambientOnly)) << "pixel " << x << "," << y << " should be in shadow";
      }
      else if (along <= 0.0 || miss > 0.3 + 0.03)
      {
        ++inLight;
        EXPECT_EQ(rgbOf(shadowed), rgbOf(plain)) << "pixel " << x << "," << y << " should be lit";
      }
    }
  }
  EXPECT_GT(inShadow, 100);
  EXPECT_GT(inLight, 100);
}

TEST(Shadows, TranslucentSpheresLetOneMinusOpacityThroughPerCrossing)
{
  // From the near side of B straight through both centres: out of B, into and out of A, so
  // (1 - opacity)^3.
  const FloatVolume spheres = twoSpheres();
  const KdTree tree(spheres.view, KdTreeOptions{});
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  RenderSettings settings = lit(true);
  settings.surfaces[0].opacity = 0.4;
  const HitQuery query(accelerator, settings.method, { 0.0 });
  const TypedVolume<float> typed(spheres.view);
  const CellBox cells = spheres.view.cells();
  const detail::RayPlacement placement(spheres.view, settings.scene);
  const detail::OcclusionTracer<float> occlusion(typed, cells, query, placement, settings, spheres.view);
  // The primary ray: from below B along the light direction, so its first hit faces A.
  Ray ray;
  ray.origin = -1.2 * LightDirection;
  ray.direction = LightDirection;
  TraversalCounters counters;
  const Hit hit = findFirstHit(typed, cells, IndexRay(ray, spheres.view), query, counters);
  ASSERT_TRUE(hit.found);
  const glm::dvec3 point = ray.origin + hit.t * ray.direction;
  EXPECT_DOUBLE_EQ(
    occlusion.transmittance(hit, point, LightDirection, Infinity, counters), (1.0 - 0.4) * (1.0 - 0.4) * (1.0 - 0.4));
  // To the far side of B only: one crossing.
  EXPECT_DOUBLE_EQ(occlusion.transmittance(hit, point, LightDirection, 0.62, counters), 1.0 - 0.4);
  EXPECT_DOUBLE_EQ(occlusion.transmittance(hit, point, -LightDirection, Infinity, counters), 1.0);
  settings.surfaces[0].opacity = 1.0;
  EXPECT_EQ(occlusion.transmittance(hit, point, LightDirection, Infinity, counters), 0.0);
  // A ray that ends inside B meets nothing.
  EXPECT_EQ(occlusion.transmittance(hit, point, LightDirection, 0.05, counters), 1.0);
}

TEST(Shadows, OcclusionRaysFindTheNextCrossingAndNeverTheirOwnStart)
{
  // Along random primary rays of a torus: from the first hit back towards the ray's origin
  // nothing lies in between (no acne); forward, the next crossing the primary traversal finds
  // is found by the occlusion ray, however close (no light leaks).
  const FloatVolume torus = torusDistanceVolume(33, 0.6, 0.25);
  const KdTree tree(torus.view, KdTreeOptions{});
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  RenderSettings settings = lit(true);
  const HitQuery query(accelerator, settings.method, { 0.0 });
  const TypedVolume<float> typed(torus.view);
  const CellBox cells = torus.view.cells();
  const detail::RayPlacement placement(torus.view, settings.scene);
  const detail::OcclusionTracer<float> occlusion(typed, cells, query, placement, settings, torus.view);
  const detail::CrossingStep step(torus.view.spacing);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int checkedForward = 0, checkedBackward = 0;
  for (int n = 0; n < 4000; ++n)
  {
    Ray ray;
    ray.origin = 2.5 * glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
    ray.direction = glm::normalize(glm::dvec3(0.5 * unit(rng), 0.5 * unit(rng), 0.5 * unit(rng)) - ray.origin);
    TraversalCounters counters;
    const Hit first = findFirstHit(typed, cells, IndexRay(ray, torus.view), query, counters);
    if (!first.found)
    {
      continue;
    }
    const glm::dvec3 point = ray.origin + first.t * ray.direction;
    ++checkedBackward;
    EXPECT_EQ(occlusion.transmittance(first, point, -ray.direction, first.t, counters), 1.0) << "ray " << n;
    Ray onward = ray;
    onward.tMin = step.onwardFrom(first.t);
    const Hit second = findFirstHit(typed, cells, IndexRay(onward, torus.view), query, counters);
    if (!second.found || second.t - first.t < 1e-4)
    {
      continue; // a tangent pair of roots: the two searches resolve them differently
    }
    ++checkedForward;
    const double gap = second.t - first.t;
    EXPECT_EQ(occlusion.transmittance(first, point, ray.direction, 1.001 * gap, counters), 0.0) << "ray " << n;
    EXPECT_EQ(occlusion.transmittance(first, point, ray.direction, 0.999 * gap, counters), 1.0) << "ray " << n;
  }
  EXPECT_GT(checkedForward, 500);
  EXPECT_GT(checkedBackward, 1000);
}

TEST(AmbientOcclusion, AnInsideCornerIsOccludedByTheIntegralOverItsHemisphere)
{
  // The planes x = 0.5 and y = 0.5 meeting at an inside corner (min(x, y) = 0.5, linear away
  // from the diagonal). From the point P = (0.5, 0.5 + d, 0.5) of the plane x = 0.5, a ray of
  // direction w (cosine-weighted about +x) of length R meets y = 0.5 where -w_y >= d / R: the
  // open fraction is 1 minus the integral of that over the hemisphere, computed here on a grid.
  const FloatVolume corner = sampleField(
    { 41, 41, 41 }, glm::dvec3(0.0), glm::dvec3(1.0 / 40.0), [](const glm::dvec3& p) { return std::min(p.x, p.y); });
  const KdTree tree(corner.view, KdTreeOptions{});
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  RenderSettings settings = lit(false);
  settings.surfaces[0].value = 0.5;
  settings.shading.ambientOcclusionSamples = 256;
  settings.shading.ambientOcclusionRadius = 0.3;
  const HitQuery query(accelerator, settings.method, { 0.5 });
  const TypedVolume<float> typed(corner.view);
  const CellBox cells = corner.view.cells();
  const detail::RayPlacement placement(corner.view, settings.scene);
  const detail::OcclusionTracer<float> occlusion(typed, cells, query, placement, settings, corner.view);
  for (const double d : { 0.1, 0.2, 0.45 })
  {
    Ray ray; // towards the plane x = 0.5 from the open side
    ray.origin = glm::dvec3(0.95, 0.5 + d, 0.5);
    ray.direction = glm::dvec3(-1.0, 0.0, 0.0);
    TraversalCounters counters;
    const Hit hit = findFirstHit(typed, cells, IndexRay(ray, corner.view), query, counters);
    ASSERT_TRUE(hit.found);
    const glm::dvec3 point = ray.origin + hit.t * ray.direction;
    ASSERT_NEAR(point.x, 0.5, 1e-9);
    double lights[1], open = 0.0;
    occlusion.visibilityAt(ray, hit, glm::dvec3(1.0, 0.0, 0.0), 12345, lights, open, counters);
    // The cosine-weighted measure of {-w_y >= d / R}: w = (cos t, sin t cos f, sin t sin f), pdf cos t sin t / pi.
    const double k = d / 0.3;
    const int steps = 2000;
    double blocked = 0.0;
    for (int i = 0; i < steps; ++i)
    {
      const double theta = (i + 0.5) / steps * 0.5 * 3.14159265358979323846;
      for (int j = 0; j < steps; ++j)
      {
        const double phi = (j + 0.5) / steps * 2.0 * 3.14159265358979323846;
        if (-std::sin(theta) * std::cos(phi) >= k)
        {
          blocked += std::cos(theta) * std::sin(theta);
        }
      }
    }
    blocked *= (0.5 * 3.14159265358979323846 / steps) * (2.0 * 3.14159265358979323846 / steps) / 3.14159265358979323846;
    EXPECT_NEAR(open, 1.0 - blocked, 0.02) << "d = " << d;
    if (d > 0.3)
    {
      EXPECT_EQ(open, 1.0); // beyond the radius from the other plane: nothing occludes
    }
    else
    {
      EXPECT_LT(open, 0.97);
    }
  }
}

TEST(AmbientOcclusion, AnOpenPlaneIsNotOccluded)
{
  // z = 0.5 of a ramp seen from above: every hemisphere ray leaves the volume without a crossing.
  const FloatVolume ramp =
    sampleField({ 24, 24, 24 }, glm::dvec3(0.0), glm::dvec3(1.0 / 23.0), [](const glm::dvec3& p) { return p.z; });
  const KdTree tree(ramp.view, KdTreeOptions{});
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  Camera camera;
  camera.position = glm::dvec3(0.5, 0.4, 3.0);
  camera.focalPoint = glm::dvec3(0.5, 0.5, 0.5);
  RenderSettings settings = lit(false);
  settings.surfaces[0].value = 0.5;
  settings.shading.lights.clear();
  const RenderResult plain = render(ramp.view, accelerator, camera, settings);
  settings.shading.ambientOcclusionSamples = 12;
  const RenderResult occluded = render(ramp.view, accelerator, camera, settings);
  EXPECT_GT(occluded.statistics.hits, 1000);
  EXPECT_EQ(occluded.statistics.counters.occlusionRays, 12 * occluded.statistics.hits);
  EXPECT_EQ(plain.image.rgba, occluded.image.rgba);
}

TEST(AmbientOcclusion, SameImageForAnyThreadsTilesAndPath)
{
  const FloatVolume ml = marschnerLobbVolume(41);
  const KdTree tree(ml.view, KdTreeOptions{});
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  RenderSettings settings = lit(true);
  settings.surfaces[0].value = 0.5;
  settings.shading.ambientOcclusionSamples = 6;
  Camera camera;
  camera.resetToBounds(ml.view.boundsMin(), ml.view.boundsMax());
  camera.elevation(30);
  camera.orthogonalizeViewUp();
  const RenderResult reference = render(ml.view, accelerator, camera, settings);
  const RenderResult plain = render(ml.view, accelerator, camera, lit(false));
  EXPECT_NE(reference.image.rgba, plain.image.rgba); // the field's folds occlude each other
  for (const auto& [threads, tile, packets] : { std::tuple{ 2, 64, true }, std::tuple{ 3, 32, false } })
  {
    settings.threads = threads;
    settings.tileSize = tile;
    settings.coherentPackets = packets;
    const RenderResult other = render(ml.view, accelerator, camera, settings);
    EXPECT_EQ(reference.image.rgba, other.image.rgba);
    EXPECT_EQ(reference.statistics.counters.occlusionRays, other.statistics.counters.occlusionRays);
    EXPECT_EQ(reference.statistics.counters.occlusionIntersectCalls, other.statistics.counters.occlusionIntersectCalls);
  }
}

TEST(AmbientOcclusion, FlatColoursTraceNoSecondaryRays)
{
  // Without shading there is no light to block: the frame is the unshaded one, no rays traced.
  const FloatVolume sphere = sphereDistanceVolume(24, glm::dvec3(0.0), 0.6);
  const KdTree tree(sphere.view, KdTreeOptions{});
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  RenderSettings settings = lit(false);
  settings.shading.enabled = false;
  const RenderResult flat = render(sphere.view, accelerator, sideCamera(), settings);
  settings.shading.shadows = true;
  settings.shading.ambientOcclusionSamples = 8;
  const RenderResult both = render(sphere.view, accelerator, sideCamera(), settings);
  EXPECT_EQ(both.statistics.counters.occlusionRays, 0);
  EXPECT_EQ(flat.image.rgba, both.image.rgba);
}

TEST(AmbientOcclusion, BadSettingsAreRefused)
{
  const FloatVolume ml = marschnerLobbVolume(9);
  const KdTree tree(ml.view, KdTreeOptions{});
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  RenderSettings settings = lit(true);
  settings.shading.ambientOcclusionSamples = 257;
  EXPECT_THROW(render(ml.view, accelerator, sideCamera(), settings), InvalidInput);
  settings.shading.ambientOcclusionSamples = 4;
  settings.shading.ambientOcclusionRadius = -1.0;
  EXPECT_THROW(render(ml.view, accelerator, sideCamera(), settings), InvalidInput);
  settings.shading.ambientOcclusionRadius = NAN;
  EXPECT_THROW(render(ml.view, accelerator, sideCamera(), settings), InvalidInput);
  settings.shading.ambientOcclusionRadius = 0.0;
  settings.shading.lights.resize(17);
  EXPECT_THROW(render(ml.view, accelerator, sideCamera(), settings), InvalidInput);
}

TEST(Occlusion, QuadraticRootsInTheUnitInterval)
{
  double roots[2];
  ASSERT_EQ(detail::quadraticRootsInUnit(1.0, -0.75, 0.125, roots), 2); // (s - 0.25)(s - 0.5)
  EXPECT_DOUBLE_EQ(roots[0], 0.25);
  EXPECT_DOUBLE_EQ(roots[1], 0.5);
  ASSERT_EQ(detail::quadraticRootsInUnit(0.0, 2.0, -1.0, roots), 1);
  EXPECT_DOUBLE_EQ(roots[0], 0.5);
  EXPECT_EQ(detail::quadraticRootsInUnit(1.0, 0.0, 1.0, roots), 0);  // no real root
  EXPECT_EQ(detail::quadraticRootsInUnit(1.0, -3.0, 2.0, roots), 1); // roots 1 and 2: only 1
  EXPECT_EQ(detail::quadraticRootsInUnit(1.0, 1.0, 0.0, roots), 0);  // roots 0 and -1: neither
}

} // namespace
