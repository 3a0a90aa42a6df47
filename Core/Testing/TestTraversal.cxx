// Traversal equivalence: brute force, uniform grid and kD-tree report bit-identical first hits.
#include "TestVolumes.h"

#include "isokd/AnalyticFields.h"
#include "isokd/Camera.h"
#include "isokd/Verification.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace
{
using namespace isokd;
using isokd::testing::Accelerated;
using isokd::testing::AllAccelerations;

void expectIdentical(const Hit& a, const Hit& b, const std::string& what)
{
  ASSERT_EQ(a.found, b.found) << what;
  if (a.found)
  {
    ASSERT_EQ(a.t, b.t) << what;
    ASSERT_EQ(a.isoIndex, b.isoIndex) << what;
    ASSERT_EQ(a.cell, b.cell) << what;
  }
}

void expectAcceleratorsAgree(const Accelerated& volume, const std::vector<Ray>& rays, const std::vector<double>& iso)
{
  int hits = 0;
  for (std::size_t r = 0; r < rays.size(); ++r)
  {
    for (IntersectionMethod m : { IntersectionMethod::Exact, IntersectionMethod::Linear })
    {
      const Hit brute = volume.hit(rays[r], m, Acceleration::None, iso);
      hits += brute.found;
      for (Acceleration a : { Acceleration::UniformGrid, Acceleration::KdTree })
      {
        expectIdentical(
          brute, volume.hit(rays[r], m, a, iso), "ray " + std::to_string(r) + " " + nameOf(m) + "/" + nameOf(a));
      }
    }
  }
  EXPECT_GT(hits, int(rays.size()) / 10);
}

std::vector<Ray> randomRays(const VolumeView& v, int count, std::uint64_t seed)
{
  std::vector<Ray> rays;
  for (int n = 0; n < count; ++n)
  {
    rays.push_back(randomRayThroughVolume(v, seed, n));
  }
  return rays;
}

/// Rays of an axis-aligned orthographic view: they run exactly along cell faces and through
/// kD-tree split planes, the hardest case for consistent cell ownership.
std::vector<Ray> axisAlignedRays(const VolumeView& v, int axis)
{
  Camera camera;
  const glm::dvec3 lo = v.boundsMin(), hi = v.boundsMax();
  camera.focalPoint = 0.5 * (lo + hi);
  glm::dvec3 offset(0.0);
  offset[axis] = 10.0 * (hi[axis] - lo[axis]);
  camera.position = camera.focalPoint + offset;
  camera.viewUp = axis == 1 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
  camera.parallelProjection = true;
  camera.parallelScale = 0.5 * glm::length(hi - lo);
  const int n = 2 * v.dimensions[0];
  const RayGenerator generator(camera, n, n);
  std::vector<Ray> rays;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      rays.push_back(generator.ray(x, y));
  return rays;
}

TEST(Traversal, MarschnerLobbRandomRays)
{
  const FloatVolume ml = marschnerLobbVolume(41);
  for (int leaf : { 1, 4, 8 })
  {
    SCOPED_TRACE("leaf " + std::to_string(leaf));
    const Accelerated volume(ml.view, leaf, leaf + 3);
    expectAcceleratorsAgree(volume, randomRays(ml.view, 3000, 17), { 0.5 });
  }
}

TEST(Traversal, SeveralIsoValuesFirstAmongThem)
{
  const FloatVolume ml = marschnerLobbVolume(33);
  const Accelerated volume(ml.view);
  expectAcceleratorsAgree(volume, randomRays(ml.view, 3000, 4), { 0.3, 0.5, 0.7 });
  // The first of several iso-surfaces is no farther than any single one of them.
  for (const Ray& ray : randomRays(ml.view, 500, 8))
  {
    const Hit all = volume.hit(ray, IntersectionMethod::Exact, Acceleration::KdTree, { 0.3, 0.5, 0.7 });
    for (double iso : { 0.3, 0.5, 0.7 })
    {
      const Hit one = volume.hit(ray, IntersectionMethod::Exact, Acceleration::KdTree, { iso });
      if (one.found)
      {
        ASSERT_TRUE(all.found);
        ASSERT_LE(all.t, one.t);
      }
    }
  }
}

TEST(Traversal, AxisAlignedRaysAlongCellFaces)
{
  const FloatVolume torus = torusDistanceVolume(32, 0.55, 0.3);
  const Accelerated volume(torus.view, 4, 4);
  for (int axis = 0; axis < 3; ++axis)
  {
    SCOPED_TRACE("axis " + std::to_string(axis));
    expectAcceleratorsAgree(volume, axisAlignedRays(torus.view, axis), { 0.0 });
  }
}

TEST(Traversal, RaysStartingInsideTheVolume)
{
  const FloatVolume sphere = sphereDistanceVolume(30, glm::dvec3(0.0), 0.7);
  const Accelerated volume(sphere.view, 4, 4);
  std::vector<Ray> rays = randomRays(sphere.view, 2000, 12);
  for (Ray& ray : rays)
  {
    ray.origin = glm::dvec3(0.05, -0.1, 0.02); // inside the sphere: every ray hits it from inside
  }
  expectAcceleratorsAgree(volume, rays, { 0.0 });
  for (const Ray& ray : rays)
  {
    const Hit hit = volume.hit(ray, IntersectionMethod::Exact, Acceleration::KdTree, { 0.0 });
    ASSERT_TRUE(hit.found);
    ASSERT_GT(hit.t, 0.0);
  }
}

TEST(Traversal, RandomIntegerVolumeWithCoarseGrid)
{
  const auto v = isokd::testing::randomVolume<std::uint8_t>({ 31, 22, 17 }, 21);
  const Accelerated volume(v.view, 4, 5);
  expectAcceleratorsAgree(volume, randomRays(v.view, 3000, 2), { 200.0 });
}

TEST(Traversal, FarLinkedTreeAgreesWithBruteForce)
{
  // 2-cell leaves over ~10^6 cells: the top right children are reached through the far table.
  const auto v = isokd::testing::randomVolume<std::uint8_t>({ 128, 128, 64 }, 11);
  const Accelerated volume(v.view, 2, 8);
  ASSERT_FALSE(volume.tree.farOffsets().empty());
  expectAcceleratorsAgree(volume, randomRays(v.view, 500, 5), { 127.5, 250.0 });
}

TEST(Traversal, KdTreeDoesLessWorkThanBruteForce)
{
  const FloatVolume sphere = sphereDistanceVolume(64, glm::dvec3(0.0), 0.3);
  const Accelerated volume(sphere.view);
  TraversalCounters brute, tree;
  for (const Ray& ray : randomRays(sphere.view, 2000, 3))
  {
    volume.hit(ray, IntersectionMethod::Exact, Acceleration::None, { 0.0 }, &brute);
    volume.hit(ray, IntersectionMethod::Exact, Acceleration::KdTree, { 0.0 }, &tree);
  }
  EXPECT_EQ(brute.intersectCalls, tree.intersectCalls); // the same cells hold the surface
  EXPECT_LT(tree.volumeAccesses * 4, brute.volumeAccesses);
  EXPECT_GT(tree.rayBoxTests, 0);
  EXPECT_EQ(brute.rayBoxTests, 0);
}
} // namespace
