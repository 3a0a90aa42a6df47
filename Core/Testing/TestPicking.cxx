// pickFirstHit against render(): at every pixel centre of a sphere and a torus the picked
// distance is the rendered depth to the last bit (and a miss where nothing is drawn), the field
// at the picked point is the iso-value (an independent trilinear evaluation), the normal is
// the unit gradient turned to the viewer, and clip planes, crop boxes, placements, opaque
// depth and projections move the pick as they move the picture. A frame that records its hit
// cells names the picked cell at every pixel, and the grid point nearest the picked point.
#include "isokd/AnalyticFields.h"
#include "isokd/Picking.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace
{
using namespace isokd;

/// The trilinear field of `v` at a world point (index space from origin and spacing).
double fieldAt(const FloatVolume& v, const glm::dvec3& world)
{
  const glm::dvec3 p = (world - v.view.origin) / v.view.spacing;
  const int i = std::min(int(std::floor(p.x)), v.view.dimensions[0] - 2);
  const int j = std::min(int(std::floor(p.y)), v.view.dimensions[1] - 2);
  const int k = std::min(int(std::floor(p.z)), v.view.dimensions[2] - 2);
  const double u = p.x - i, w = p.y - j, s = p.z - k;
  auto at = [&](int a, int b, int c)
  { return double(v.scalars[a + std::size_t(v.view.dimensions[0]) * (b + std::size_t(v.view.dimensions[1]) * c)]); };
  double value = 0.0;
  for (int corner = 0; corner < 8; ++corner)
  {
    const int a = corner & 1, b = corner >> 1 & 1, c = corner >> 2;
    value += (a ? u : 1 - u) * (b ? w : 1 - w) * (c ? s : 1 - s) * at(i + a, j + b, k + c);
  }
  return value;
}

struct Scene
{
  FloatVolume volume;
  KdTree tree;
  Camera camera;
  RenderSettings settings;
  explicit Scene(FloatVolume v)
    : volume(std::move(v))
    , tree(volume.view, KdTreeOptions{})
  {
    camera.resetToBounds(volume.view.boundsMin(), volume.view.boundsMax());
    camera.elevation(25);
    camera.azimuth(35);
    camera.orthogonalizeViewUp();
    settings.width = 57;
    settings.height = 43;
    settings.surfaces = { { 0.0, glm::dvec3(1.0), 1.0 } };
  }
  Accelerator accelerator() const { return { Acceleration::KdTree, nullptr, &tree }; }
  RenderResult draw(bool recordHitCells = false) const
  {
    RenderSettings s = settings;
    s.recordHitCells = recordHitCells;
    return render(volume.view, accelerator(), camera, s);
  }
  PickedPoint pick(double x, double y) const
  {
    return pickFirstHit(volume.view, accelerator(), camera, settings, x, y);
  }
};

/// Every pixel centre: picked distance == rendered depth (as float: the depth buffer's type,
/// and as the double that made it), hit == drawn, surface and field checked; the frame's
/// recorded hit cell is the picked cell, its nearest grid point a corner of that cell within
/// half a cell of the picked point on each axis (-1s where nothing was hit), and recording them
/// changes no pixel. Returns the hits.
int expectPicksMatchTheRender(const Scene& scene)
{
  const RenderResult frame = scene.draw(true);
  const RenderResult plain = scene.draw(false);
  EXPECT_TRUE(plain.image.hitCell.empty() && plain.image.nearestPoint.empty());
  EXPECT_EQ(plain.image.rgba, frame.image.rgba);
  EXPECT_EQ(plain.image.depth, frame.image.depth);
  EXPECT_EQ(plain.image.surface, frame.image.surface);
  const ValueRange range = computeValueRange(scene.volume.view, 1);
  int hits = 0;
  for (int y = 0; y < scene.settings.height; ++y)
  {
    for (int x = 0; x < scene.settings.width; ++x)
    {
      const std::size_t pixel = std::size_t(y) * scene.settings.width + x;
      const PickedPoint p = scene.pick(x + 0.5, y + 0.5);
      EXPECT_EQ(p.hit, frame.image.surface[pixel] >= 0) << x << "," << y;
      if (!p.hit || frame.image.surface[pixel] < 0)
      {
        EXPECT_EQ(frame.image.hitCell[pixel], CellIndex({ -1, -1, -1 }));
        EXPECT_EQ(frame.image.nearestPoint[pixel], CellIndex({ -1, -1, -1 }));
        continue;
      }
      ++hits;
      EXPECT_EQ(float(p.distance), frame.image.depth[pixel]) << x << "," << y;
      EXPECT_EQ(p.surface, frame.image.surface[pixel]);
      const double iso = scene.settings.surfaces[p.surface].value;
      EXPECT_EQ(p.position, p.ray.origin + p.distance * p.ray.direction);
      // The point in the volume's own frame (the placement maps world to it).
      const glm::dvec3 inVolume = scene.settings.scene.worldToVolume
        ? glm::dvec3(*scene.settings.scene.worldToVolume * glm::dvec4(p.position, 1.0))
        : p.position;
      EXPECT_NEAR(fieldAt(scene.volume, inVolume), iso, 1e-9 * (range.max - range.min)) << x << "," << y;
      const glm::dvec3 cellLo =
        scene.volume.view.origin + glm::dvec3(p.cell[0], p.cell[1], p.cell[2]) * scene.volume.view.spacing;
      for (int a = 0; a < 3; ++a)
      {
        EXPECT_GE(inVolume[a], cellLo[a] - 1e-9);
        EXPECT_LE(inVolume[a], cellLo[a] + scene.volume.view.spacing[a] + 1e-9);
        const double index = (inVolume[a] - scene.volume.view.origin[a]) / scene.volume.view.spacing[a];
        const int nearest = frame.image.nearestPoint[pixel][a];
        EXPECT_TRUE(nearest == p.cell[a] || nearest == p.cell[a] + 1) << x << "," << y;
        EXPECT_LE(std::fabs(index - nearest), 0.5 + 1e-9) << x << "," << y;
      }
      EXPECT_EQ(frame.image.hitCell[pixel], p.cell) << x << "," << y;
      EXPECT_NEAR(glm::length(p.normal), 1.0, 1e-12);
      EXPECT_LE(glm::dot(p.normal, p.ray.direction), 0.0);
      EXPECT_NEAR(std::fabs(glm::dot(p.normal, glm::normalize(p.gradient))), 1.0, 1e-12);
    }
  }
  return hits;
}

TEST(Picking, EveryPixelCentreOfASphereAndATorusIsTheRenderedDepth)
{
  Scene sphere(sphereDistanceVolume(24, glm::dvec3(0.1, -0.05, 0.0), 0.6));
  EXPECT_GT(expectPicksMatchTheRender(sphere), 150);
  Scene torus(torusDistanceVolume(32, 0.6, 0.25));
  EXPECT_GT(expectPicksMatchTheRender(torus), 200);
  // Two surfaces, the outer translucent: the pick is the first crossing, as the depth.
  torus.settings.surfaces = { { 0.1, glm::dvec3(1.0), 0.4 }, { -0.05, glm::dvec3(1.0), 1.0 } };
  EXPECT_GT(expectPicksMatchTheRender(torus), 200);
  // Ray by ray, as the packets.
  torus.settings.coherentPackets = false;
  EXPECT_GT(expectPicksMatchTheRender(torus), 200);
}

TEST(Picking, RayAtAPixelCentreIsThatPixelsRay)
{
  Camera camera;
  camera.resetToBounds(glm::dvec3(-1.0), glm::dvec3(1.0));
  camera.elevation(20);
  const glm::dmat4 clipToWorld = glm::inverse(glm::perspective(glm::radians(30.0), 31.0 / 17.0, 0.5, 20.0) *
    glm::lookAt(camera.position, camera.focalPoint, camera.viewUp));
  for (const bool parallel : { false, true })
  {
    camera.parallelProjection = parallel;
    for (const RayGenerator& rays : { RayGenerator(camera, 31, 17), RayGenerator(camera, 31, 17, clipToWorld) })
    {
      for (int y = 0; y < 17; ++y)
      {
        for (int x = 0; x < 31; ++x)
        {
          const Ray a = rays.ray(x, y), b = rays.rayAt(x + 0.5, y + 0.5);
          EXPECT_EQ(a.origin, b.origin);
          EXPECT_EQ(a.direction, b.direction);
        }
      }
    }
  }
}

TEST(Picking, SphereNormalsPointOutOfTheCentre)
{
  const glm::dvec3 centre(0.1, -0.05, 0.0);
  const Scene sphere(sphereDistanceVolume(40, centre, 0.6));
  const PickedPoint p = sphere.pick(28.5, 21.5);
  ASSERT_TRUE(p.hit);
  EXPECT_NEAR(glm::length(p.position - centre), 0.6, 2e-3);
  EXPECT_GT(glm::dot(p.normal, glm::normalize(p.position - centre)), 0.999);
}

TEST(Picking, TheSceneMovesThePickAsItMovesThePicture)
{
  Scene scene(sphereDistanceVolume(24, glm::dvec3(0.0), 0.6));
  scene.settings.scene.clipPlanes = { glm::dvec4(0.3, 0.2, -1.0, 0.05) };
  EXPECT_GT(expectPicksMatchTheRender(scene), 100);
  scene.settings.scene.clipPlanes.clear();
  scene.settings.scene.cropBoxes = { { glm::dvec3(-1.0), glm::dvec3(1.0, 1.0, 0.1) },
    { glm::dvec3(-1.0, 0.2, -1.0), glm::dvec3(1.0) } };
  EXPECT_GT(expectPicksMatchTheRender(scene), 100);
  scene.settings.scene.cropBoxes.clear();
  // A translated, rotated and scaled volume under a projection (VTK's path).
  glm::dmat4 toWorld = glm::rotate(
    glm::translate(glm::dmat4(1.0), glm::dvec3(0.4, -0.2, 0.1)), 0.7, glm::normalize(glm::dvec3(1.0, 2.0, 0.5)));
  toWorld = glm::scale(toWorld, glm::dvec3(1.2, 0.9, 1.0));
  scene.settings.scene.worldToVolume = glm::inverse(toWorld);
  scene.settings.scene.clipToWorld = glm::inverse(glm::perspective(glm::radians(30.0), 57.0 / 43.0, 0.5, 20.0) *
    glm::lookAt(scene.camera.position, scene.camera.focalPoint, scene.camera.viewUp));
  EXPECT_GT(expectPicksMatchTheRender(scene), 150);
  // Opaque geometry in front of part of the image hides the surface there.
  scene.settings.scene.maxDistance.assign(std::size_t(57) * 43, std::numeric_limits<float>::infinity());
  for (std::size_t n = 0; n < scene.settings.scene.maxDistance.size(); n += 2)
  {
    scene.settings.scene.maxDistance[n] = 0.1f;
  }
  EXPECT_GT(expectPicksMatchTheRender(scene), 60);
  scene.settings.scene.maxDistance.clear();
  // Outside the traced region: background, no hit.
  scene.settings.scene.region = { 0, 0, 30, 43 };
  EXPECT_GT(expectPicksMatchTheRender(scene), 20);
}

TEST(Picking, SubPixelPointsAndBadPoints)
{
  const Scene sphere(sphereDistanceVolume(24, glm::dvec3(0.0), 0.6));
  const PickedPoint centre = sphere.pick(28.5, 21.5), off = sphere.pick(28.75, 21.25);
  ASSERT_TRUE(centre.hit && off.hit);
  EXPECT_NE(centre.distance, off.distance);
  EXPECT_NEAR(glm::length(off.position), 0.6, 4e-3); // the sampled distance field's error
  EXPECT_FALSE(sphere.pick(0.0, 0.0).hit);           // a corner of the image: background
  EXPECT_NO_THROW(sphere.pick(57.0, 43.0));
  for (const auto& [x, y] : { std::pair(-0.5, 10.0), std::pair(10.0, 43.01), std::pair(std::nan(""), 1.0),
         std::pair(1.0, std::numeric_limits<double>::infinity()) })
  {
    EXPECT_THROW(sphere.pick(x, y), InvalidInput) << x << "," << y;
  }
  RenderSettings none = sphere.settings;
  none.surfaces.clear();
  EXPECT_THROW(pickFirstHit(sphere.volume.view, sphere.accelerator(), sphere.camera, none, 1.0, 1.0), InvalidInput);
}

} // namespace
