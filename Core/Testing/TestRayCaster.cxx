// Ray caster: determinism across thread counts, colours per iso-value, depth, shading, translucency, embedding.
#include "TestVolumes.h"

#include "isokd/AnalyticFields.h"
#include "isokd/RayCaster.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace
{
using namespace isokd;

Camera defaultCamera(const VolumeView& v)
{
  Camera camera;
  camera.resetToBounds(v.boundsMin(), v.boundsMax());
  camera.elevation(30);
  camera.azimuth(30);
  camera.orthogonalizeViewUp();
  return camera;
}

/// On the +z axis at distance 5, looking at the origin, y up, 30 degrees.
Camera frontCamera()
{
  Camera camera;
  camera.position = glm::dvec3(0.0, 0.0, 5.0);
  camera.focalPoint = glm::dvec3(0.0);
  camera.viewUp = glm::dvec3(0.0, 1.0, 0.0);
  camera.viewAngle = 30.0;
  return camera;
}

RenderSettings settingsFor(std::vector<IsoSurface> surfaces, int size = 96)
{
  RenderSettings s;
  s.width = size;
  s.height = size + 7; // not square, not a multiple of the tile size
  s.surfaces = std::move(surfaces);
  s.background = glm::dvec3(0.1, 0.2, 0.3);
  return s;
}

TEST(RayCaster, BitIdenticalForAnyThreadCount)
{
  const FloatVolume ml = marschnerLobbVolume(41);
  KdTree tree(ml.view, KdTreeOptions{});
  const Accelerator accel{ Acceleration::KdTree, nullptr, &tree };
  RenderSettings settings = settingsFor({ { 0.5, { 1.0, 0.8, 0.6 } } }, 128);
  RenderResult images[3];
  const int threads[3] = { 1, 2, 3 };
  for (int n = 0; n < 3; ++n)
  {
    settings.threads = threads[n];
    settings.tileSize = 8 + 5 * n;
    images[n] = render(ml.view, accel, defaultCamera(ml.view), settings);
  }
  for (int n = 1; n < 3; ++n)
  {
    EXPECT_EQ(images[0].image.rgba, images[n].image.rgba);
    ASSERT_EQ(std::memcmp(images[0].image.depth.data(), images[n].image.depth.data(),
                images[0].image.depth.size() * sizeof(float)),
      0);
    EXPECT_EQ(images[0].statistics.counters.intersectCalls, images[n].statistics.counters.intersectCalls);
    EXPECT_EQ(images[0].statistics.counters.volumeAccesses, images[n].statistics.counters.volumeAccesses);
    EXPECT_EQ(images[0].statistics.counters.rayBoxTests, images[n].statistics.counters.rayBoxTests);
  }
  EXPECT_GT(images[0].statistics.hits, 1000);
}

TEST(RayCaster, DepthAndColourPerSurface)
{
  // Two nested spheres of the distance field: radius 0.4 (iso -0.2) inside radius 0.6 (iso 0).
  const FloatVolume sphere = sphereDistanceVolume(48, glm::dvec3(0.0), 0.6);
  KdTree tree(sphere.view, KdTreeOptions{});
  Camera camera = frontCamera();
  RenderSettings settings = settingsFor({ { -0.2, { 1.0, 0.0, 0.0 } }, { 0.0, { 0.0, 1.0, 0.0 } } }, 65);
  settings.height = 65;
  settings.shading.enabled = false;
  const RenderResult r = render(sphere.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings);
  const std::size_t centre = 32 * 65 + 32;
  EXPECT_EQ(r.image.surface[centre], 1); // the outer sphere hides the inner one
  EXPECT_NEAR(r.image.depth[centre], 5.0 - 0.6, 2e-3);
  EXPECT_EQ(r.image.rgba[4 * centre + 1], 255);
  EXPECT_EQ(r.image.rgba[4 * centre + 0], 0);
  EXPECT_EQ(r.image.rgba[4 * centre + 3], 255);
  // A corner pixel misses: background colour, alpha 0, infinite depth, no surface.
  EXPECT_EQ(r.image.surface[0], -1);
  EXPECT_TRUE(std::isinf(r.image.depth[0]));
  EXPECT_EQ(r.image.rgba[0], std::lround(0.1 * 255));
  EXPECT_EQ(r.image.rgba[2], std::lround(0.3 * 255));
  EXPECT_EQ(r.image.rgba[3], 0);

  // Only the inner surface requested: it shows through, nearer the centre.
  settings.surfaces = { { -0.2, { 1.0, 0.0, 0.0 } } };
  const RenderResult inner = render(sphere.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings);
  EXPECT_EQ(inner.image.surface[centre], 0);
  EXPECT_NEAR(inner.image.depth[centre], 5.0 - 0.4, 2e-3);
  EXPECT_EQ(inner.image.rgba[4 * centre + 0], 255);
}

TEST(RayCaster, TranslucentSurfacesCompositeFrontToBack)
{
  // The nested spheres, unshaded (flat colours), the outer one (green) at opacity 0.4:
  //  - through the centre: outer front, then the opaque inner sphere (red):
  //    0.4 green + 0.6 red, alpha 1, depth of the outer sphere;
  //  - through the outer shell only (between radii 0.4 and 0.6): its front and back crossing:
  //    0.4 g + 0.6 * 0.4 g + 0.36 background, alpha 1 - 0.36.
  const FloatVolume sphere = sphereDistanceVolume(48, glm::dvec3(0.0), 0.6);
  KdTree tree(sphere.view, KdTreeOptions{});
  Camera camera = frontCamera();
  camera.parallelProjection = true;
  camera.parallelScale = 1.0; // pixel x in [-1, 1]
  RenderSettings settings = settingsFor({ { -0.2, { 1.0, 0.0, 0.0 }, 1.0 }, { 0.0, { 0.0, 1.0, 0.0 }, 0.4 } }, 65);
  settings.height = 65;
  settings.shading.enabled = false;
  for (bool packets : { true, false })
  {
    settings.coherentPackets = packets;
    const RenderResult r = render(sphere.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings);
    const std::uint8_t* centre = &r.image.rgba[4 * (32 * 65 + 32)];
    EXPECT_EQ(centre[0], std::lround(0.6 * 255));
    EXPECT_EQ(centre[1], std::lround(0.4 * 255));
    EXPECT_EQ(centre[2], 0);
    EXPECT_EQ(centre[3], 255);
    EXPECT_EQ(r.image.surface[32 * 65 + 32], 1); // the outer surface is hit first
    EXPECT_NEAR(r.image.depth[32 * 65 + 32], 5.0 - 0.6, 2e-3);
    const std::uint8_t* shell = &r.image.rgba[4 * (32 * 65 + 32 + 16)]; // x = 0.5
    EXPECT_EQ(shell[0], std::lround(0.36 * 0.1 * 255));
    EXPECT_EQ(shell[1], std::lround((0.4 + 0.24 + 0.36 * 0.2) * 255));
    EXPECT_EQ(shell[2], std::lround(0.36 * 0.3 * 255));
    EXPECT_EQ(shell[3], std::lround(0.64 * 255));
  }
  // Every surface opaque: the same picture as before translucency existed (the outer hides all).
  settings.surfaces[1].opacity = 1.0;
  const RenderResult opaque = render(sphere.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings);
  EXPECT_EQ(opaque.image.rgba[4 * (32 * 65 + 32) + 1], 255);
  EXPECT_EQ(opaque.image.rgba[4 * (32 * 65 + 32) + 0], 0);
  // Opacities outside [0, 1] are refused.
  settings.surfaces[1].opacity = 1.5;
  EXPECT_THROW(render(sphere.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings), InvalidInput);
}

TEST(RayCaster, TranslucentLayersStopAtAccumulatedOpacity)
{
  // Many nested translucent spheres (opacity 0.5 each): a central ray crosses 2 per sphere, but
  // stops once 0.99 is reached: after 7 crossings (1 - 0.5^7 = 0.992), all in front.
  const FloatVolume sphere = sphereDistanceVolume(48, glm::dvec3(0.0), 0.6);
  KdTree tree(sphere.view, KdTreeOptions{});
  Camera camera = frontCamera();
  camera.parallelProjection = true;
  camera.parallelScale = 1.0;
  std::vector<IsoSurface> layers;
  for (int n = 0; n < 10; ++n)
  {
    layers.push_back({ -0.5 + 0.05 * n, glm::dvec3(n % 2, 1 - n % 2, 0.0), 0.5 });
  }
  RenderSettings settings = settingsFor(layers, 33);
  settings.height = 33;
  settings.shading.enabled = false;
  const RenderResult r = render(sphere.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings);
  // Front crossings of spheres 9, 8, ..., 3 (radii 0.55 down to 0.25): 7 layers, odd n red.
  double red = 0.0, green = 0.0, remaining = 1.0;
  for (int n = 9; n >= 3; --n)
  {
    (n % 2 ? red : green) += remaining * 0.5;
    remaining *= 0.5;
  }
  const std::uint8_t* centre = &r.image.rgba[4 * (16 * 33 + 16)];
  EXPECT_EQ(centre[0], std::lround((red + remaining * 0.1) * 255));
  EXPECT_EQ(centre[1], std::lround((green + remaining * 0.2) * 255));
  EXPECT_EQ(centre[3], std::lround((1.0 - remaining) * 255));
}

TEST(RayCaster, RegionTracesOnlyItsPixels)
{
  const FloatVolume ml = marschnerLobbVolume(33);
  const KdTree tree(ml.view, KdTreeOptions{});
  RenderSettings settings = settingsFor({ { 0.5, { 0.9, 0.8, 0.7 } } });
  const Camera camera = defaultCamera(ml.view);
  const RenderResult full = render(ml.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings);
  settings.scene.region = { 13, 21, 70, 90 }; // not aligned to packets or tiles
  const RenderResult part = render(ml.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings);
  int inside = 0;
  for (int y = 0; y < settings.height; ++y)
  {
    for (int x = 0; x < settings.width; ++x)
    {
      const std::size_t p = std::size_t(y) * settings.width + x;
      if (x >= 13 && x < 70 && y >= 21 && y < 90)
      {
        ASSERT_EQ(0, std::memcmp(&full.image.rgba[4 * p], &part.image.rgba[4 * p], 4)) << x << "," << y;
        ASSERT_EQ(full.image.depth[p], part.image.depth[p]);
        inside += full.image.surface[p] >= 0;
      }
      else
      {
        ASSERT_EQ(part.image.rgba[4 * p + 0], std::lround(0.1 * 255));
        ASSERT_EQ(part.image.rgba[4 * p + 2], std::lround(0.3 * 255));
        ASSERT_EQ(part.image.rgba[4 * p + 3], 0);
        ASSERT_EQ(part.image.surface[p], -1);
        ASSERT_TRUE(std::isinf(part.image.depth[p]));
      }
    }
  }
  EXPECT_GT(inside, 500);
  EXPECT_LT(part.statistics.counters.intersectCalls, full.statistics.counters.intersectCalls);
}

TEST(RayCaster, ParallelProjectionDepthIsThePlaneDistance)
{
  // Ramp f = z: the iso-surface z = 0.25 is a plane; orthographic rays along -z all hit it at
  // the same distance.
  std::vector<double> data(9 * 9 * 9);
  for (std::size_t n = 0; n < data.size(); ++n)
  {
    data[n] = double(n / 81) * 0.125 - 0.5;
  }
  VolumeView v;
  v.scalars = data.data();
  v.type = ScalarType::Float64;
  v.dimensions = { 9, 9, 9 };
  v.spacing = glm::dvec3(0.125);
  v.origin = glm::dvec3(-0.5);
  Camera camera;
  camera.position = glm::dvec3(0.0, 0.0, 3.0);
  camera.parallelProjection = true;
  camera.parallelScale = 0.4;
  RenderSettings settings = settingsFor({ { 0.25, glm::dvec3(1.0) } }, 32);
  const RenderResult r = render(v, { Acceleration::None, nullptr, nullptr }, camera, settings);
  for (float d : r.image.depth)
  {
    ASSERT_NEAR(d, 3.0 - 0.25, 1e-6);
  }
  // Shading: the normal faces the headlight, so every pixel is ambient + diffuse + specular.
  const double expected = 0.1 + 0.7 + 0.3;
  EXPECT_EQ(r.image.rgba[0], std::lround(std::min(1.0, expected) * 255));
}

TEST(RayCaster, ShadingFollowsBlinnPhongHeadlight)
{
  Shading shading;
  const glm::dvec3 direction(0.0, 0.0, -1.0), color(0.5, 0.25, 1.0);
  const glm::dvec3 tilted = glm::normalize(glm::dvec3(0.0, std::sin(0.5), std::cos(0.5)));
  const glm::dvec3 shaded = shadeHit(tilted * 3.0, direction, color, shading);
  const double cosine = std::cos(0.5);
  EXPECT_NEAR(shaded.x, 0.5 * (0.1 + 0.7 * cosine) + 0.3 * std::pow(cosine, 20.0), 1e-12);
  // Two-sided: the opposite gradient shades the same.
  const glm::dvec3 back = shadeHit(-tilted, direction, color, shading);
  EXPECT_NEAR(back.y, shaded.y, 1e-12);
  shading.enabled = false;
  EXPECT_EQ(shadeHit(tilted, direction, color, shading), color);
}
} // namespace

namespace
{
using namespace isokd;

/// The sphere of radius 0.6 seen along -z from z = 5 by a 33x33 camera.
struct SphereScene
{
  FloatVolume sphere = sphereDistanceVolume(40, glm::dvec3(0.0), 0.6);
  KdTree tree{ sphere.view, KdTreeOptions{} };
  Camera camera;
  RenderSettings settings;
  static constexpr std::size_t Centre = 16 * 33 + 16;

  SphereScene()
  {
    camera.position = glm::dvec3(0.0, 0.0, 5.0);
    camera.viewAngle = 20.0;
    settings.width = settings.height = 33;
    settings.surfaces = { { 0.0, glm::dvec3(1.0, 0.5, 0.25) } };
  }
  RenderResult draw() const { return render(sphere.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings); }
};

TEST(RayCasterEmbedding, VolumeTransformMovesAndScalesTheSurface)
{
  SphereScene plain;
  const RenderResult reference = plain.draw();
  // The volume placed at x = +10: the camera moved along sees the same picture.
  SphereScene moved;
  moved.camera.position.x += 10.0;
  moved.camera.focalPoint.x += 10.0;
  moved.settings.scene.worldToVolume = glm::dmat4(1.0);
  (*moved.settings.scene.worldToVolume)[3] = glm::dvec4(-10.0, 0.0, 0.0, 1.0);
  const RenderResult shifted = moved.draw();
  for (std::size_t p = 0; p < reference.image.depth.size(); ++p)
  {
    ASSERT_EQ(shifted.image.surface[p], reference.image.surface[p]) << p;
    if (reference.image.surface[p] >= 0)
    {
      ASSERT_NEAR(shifted.image.depth[p], reference.image.depth[p], 1e-4) << p;
    }
    ASSERT_NEAR(shifted.image.rgba[4 * p], reference.image.rgba[4 * p], 1) << p;
  }
  // Scaled by 2 about the origin and seen from twice as far: same picture, twice the depth.
  SphereScene scaled;
  scaled.camera.position *= 2.0;
  scaled.settings.scene.worldToVolume = glm::dmat4(0.5);
  (*scaled.settings.scene.worldToVolume)[3][3] = 1.0;
  const RenderResult doubled = scaled.draw();
  EXPECT_NEAR(doubled.image.depth[SphereScene::Centre], 2.0 * reference.image.depth[SphereScene::Centre], 1e-3);
  EXPECT_NEAR(doubled.image.rgba[4 * SphereScene::Centre], reference.image.rgba[4 * SphereScene::Centre], 1);
}

TEST(RayCasterEmbedding, FirstHitsShadedInLanesAsEachCrossingIsShaded)
{
  // A block's opaque first hits are shaded together in lanes after its traversal, their pixels
  // written from the lanes (colour over the background, window depth); the rays of crop boxes
  // are traced one by one, each crossing shaded as it is found and its pixel written alone. A
  // crop box around everything leaves the hits as they are, so both ways must give the same
  // bytes, with a rotated and scaled placement (gradients through the normal matrix), every
  // kind of light, a background, a projection and an image whose blocks are cut at its edges.
  SphereScene lanes;
  lanes.settings.width = 45;
  lanes.settings.height = 37;
  lanes.settings.background = glm::dvec3(0.2, 0.7, 0.45);
  lanes.camera.position = glm::dvec3(1.0, 2.0, 5.0);
  lanes.settings.scene.clipToWorld = glm::inverse(glm::perspective(glm::radians(20.0), 45.0 / 37.0, 1.0, 10.0) *
    glm::lookAt(lanes.camera.position, glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0)));
  glm::dmat4 toVolume = glm::rotate(glm::dmat4(1.0), 0.4, glm::dvec3(0.3, 1.0, -0.2));
  toVolume = glm::scale(toVolume, glm::dvec3(1.0, 0.8, 1.3));
  lanes.settings.scene.worldToVolume = toVolume;
  Light key;
  key.direction = glm::normalize(glm::dvec3(0.3, 0.2, 1.0));
  Light lamp;
  lamp.positional = true;
  lamp.position = glm::dvec3(1.0, 2.0, 4.0);
  lamp.direction = glm::normalize(lamp.position);
  lamp.attenuation = glm::dvec3(0.5, 0.1, 0.02);
  lamp.coneAngle = 40.0;
  lamp.exponent = 3.0;
  lanes.settings.shading.lights = { key, lamp };
  SphereScene oneByOne = lanes;
  oneByOne.settings.scene.cropBoxes = { std::make_pair(glm::dvec3(-1e3), glm::dvec3(1e3)) };
  for (const bool headlight : { false, true })
  {
    if (headlight)
    {
      lanes.settings.shading.lights.clear();
      oneByOne.settings.shading.lights.clear();
    }
    const RenderResult a = lanes.draw(), b = oneByOne.draw();
    EXPECT_EQ(a.statistics.hits, b.statistics.hits);
    EXPECT_GT(a.statistics.hits, 300);
    EXPECT_EQ(a.image.depth, b.image.depth);
    EXPECT_EQ(a.image.surface, b.image.surface);
    EXPECT_EQ(a.image.windowDepth, b.image.windowDepth);
    EXPECT_EQ(a.image.rgba, b.image.rgba) << (headlight ? "headlight" : "lights");
  }
}

TEST(RayCasterEmbedding, ARecycledImageGivesTheSameFrame)
{
  // A frame drawn into an earlier frame's buffers (of another size, with and without window
  // depths, with other pixels hit) is the fresh frame, byte for byte.
  SphereScene small, projected;
  small.settings.width = 29;
  small.settings.height = 23;
  projected.settings.width = projected.settings.height = 41;
  projected.settings.scene.clipToWorld = glm::inverse(glm::perspective(glm::radians(20.0), 1.0, 1.0, 20.0) *
    glm::lookAt(projected.camera.position, glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0)));
  projected.settings.background = glm::dvec3(0.2, 0.4, 0.6);
  auto expectSame = [](const RenderedImage& a, const RenderedImage& b)
  {
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    EXPECT_EQ(a.rgba, b.rgba);
    EXPECT_EQ(a.depth, b.depth);
    EXPECT_EQ(a.surface, b.surface);
    EXPECT_EQ(a.windowDepth, b.windowDepth);
  };
  const RenderResult freshSmall = small.draw(), freshProjected = projected.draw();
  ASSERT_TRUE(freshSmall.image.windowDepth.empty());
  ASSERT_EQ(freshProjected.image.windowDepth.size(), 41u * 41u);
  RenderResult again = render(small.sphere.view, { Acceleration::KdTree, nullptr, &small.tree }, small.camera,
    small.settings, projected.draw().image); // larger, window depths, another background
  expectSame(again.image, freshSmall.image);
  again = render(projected.sphere.view, { Acceleration::KdTree, nullptr, &projected.tree }, projected.camera,
    projected.settings, std::move(again.image)); // smaller, none
  expectSame(again.image, freshProjected.image);
}

TEST(RayCasterEmbedding, ClipPlaneCropBoxAndOpaqueDepthLimitTheRays)
{
  SphereScene scene;
  EXPECT_NEAR(scene.draw().image.depth[SphereScene::Centre], 5.0 - 0.6, 2e-3);
  // Keep z <= 0: the front cap is cut away, the ray meets the back of the sphere from inside.
  scene.settings.scene.clipPlanes = { glm::dvec4(0.0, 0.0, -1.0, 0.0) };
  EXPECT_NEAR(scene.draw().image.depth[SphereScene::Centre], 5.0 + 0.6, 2e-3);
  scene.settings.scene.clipPlanes.clear();
  scene.settings.scene.cropBoxes = { std::make_pair(glm::dvec3(-1.0), glm::dvec3(1.0, 1.0, 0.0)) };
  EXPECT_NEAR(scene.draw().image.depth[SphereScene::Centre], 5.0 + 0.6, 2e-3);
  // A union of boxes: the nearest hit in any of them (here the front cap again).
  scene.settings.scene.cropBoxes.push_back(std::make_pair(glm::dvec3(-1.0, -1.0, 0.3), glm::dvec3(1.0)));
  EXPECT_NEAR(scene.draw().image.depth[SphereScene::Centre], 5.0 - 0.6, 2e-3);
  scene.settings.scene.cropBoxes.clear();
  std::vector<float>& opaque = scene.settings.scene.maxDistance;
  opaque.assign(33 * 33, 4.0f); // geometry in front of the sphere hides it
  EXPECT_EQ(scene.draw().image.surface[SphereScene::Centre], -1);
  std::fill(opaque.begin(), opaque.end(), 4.5f); // behind the front surface: the sphere shows
  EXPECT_NEAR(scene.draw().image.depth[SphereScene::Centre], 5.0 - 0.6, 2e-3);
}

TEST(RayCasterEmbedding, WindowDepthUnderTheGivenProjection)
{
  SphereScene scene;
  EXPECT_TRUE(scene.draw().image.windowDepth.empty()); // only with a projection
  // OpenGL's perspective (near 1, far 10) looking from z = 5 at the origin: the camera's rays.
  const double near = 1.0, far = 10.0;
  const glm::dmat4 projection = glm::perspective(glm::radians(20.0), 1.0, near, far) *
    glm::lookAt(glm::dvec3(0.0, 0.0, 5.0), glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0));
  scene.settings.scene.clipToWorld = glm::inverse(projection);
  const RenderResult result = scene.draw();
  // The front of the sphere at distance d = 4.4: ndc z = (f + n) / (f - n) - 2 f n / ((f - n) d).
  const double d = 5.0 - 0.6, ndc = (far + near) / (far - near) - 2.0 * far * near / ((far - near) * d);
  EXPECT_NEAR(result.image.windowDepth[SphereScene::Centre], 0.5 * ndc + 0.5, 2e-4);
  EXPECT_EQ(result.image.windowDepth[0], 1.0f); // a corner misses the sphere
}

TEST(RayCasterEmbedding, RayDistanceOfAWindowDepthInvertsTheWindowDepth)
{
  // A z-buffer value back to the distance along the pixel's ray, perspective and parallel.
  const glm::dmat4 view = glm::lookAt(glm::dvec3(1.0, 2.0, 9.0), glm::dvec3(0.2, -0.1, 0.0), glm::dvec3(0.0, 1.0, 0.0));
  Camera camera;
  camera.position = glm::dvec3(1.0, 2.0, 9.0);
  camera.focalPoint = glm::dvec3(0.2, -0.1, 0.0);
  for (const bool parallel : { false, true })
  {
    camera.parallelProjection = parallel;
    const glm::dmat4 worldToClip =
      (parallel ? glm::ortho(-3.0, 3.0, -2.0, 2.0, 0.5, 30.0) : glm::perspective(glm::radians(35.0), 1.5, 0.5, 30.0)) *
      view;
    const int width = 48, height = 32;
    const RayGenerator rays(camera, width, height, glm::inverse(worldToClip));
    for (const auto& [x, y] : { std::pair{ 0, 0 }, std::pair{ 17, 30 }, std::pair{ 47, 5 } })
    {
      const Ray ray = rays.ray(x, y);
      const double ndcX = 2.0 * (x + 0.5) / width - 1.0, ndcY = 2.0 * (y + 0.5) / height - 1.0;
      for (const double distance : { 1.0, 7.25, 20.0 })
      {
        const double depth = windowDepthOf(worldToClip, ray.origin + distance * ray.direction);
        EXPECT_GT(depth, 0.0);
        EXPECT_LT(depth, 1.0);
        EXPECT_NEAR(distanceAtWindowDepth(glm::inverse(worldToClip), ray, ndcX, ndcY, depth), distance, 1e-9 * distance)
          << (parallel ? "parallel" : "perspective") << " pixel " << x << "," << y;
      }
    }
  }
}

TEST(RayCasterEmbedding, SceneLights)
{
  SphereScene scene;
  const RenderResult headlight = scene.draw();
  scene.settings.shading.lights = { Light{ glm::dvec3(0.0, 0.0, 1.0), glm::dvec3(1.0), 1.0 } };
  const RenderResult front = scene.draw();
  for (int c = 0; c < 3; ++c)
  {
    EXPECT_NEAR(front.image.rgba[4 * SphereScene::Centre + c], headlight.image.rgba[4 * SphereScene::Centre + c], 1);
  }
  scene.settings.shading.lights = { Light{ glm::dvec3(0.0, 0.0, -1.0), glm::dvec3(1.0), 1.0 } };
  const RenderResult behind = scene.draw(); // lit from behind: only the ambient term
  EXPECT_EQ(behind.image.rgba[4 * SphereScene::Centre], std::lround(0.1 * 255));
  scene.settings.shading.lights = { Light{ glm::dvec3(0.0, 0.0, 1.0), glm::dvec3(1.0, 0.0, 0.0), 0.5 } };
  const RenderResult red = scene.draw(); // half-intensity red light: green only from ambient
  EXPECT_EQ(red.image.rgba[4 * SphereScene::Centre + 1], std::lround(0.5 * 0.1 * 255));
  // A point light on the axis at z = 2.6 (2 units in front of the surface), attenuation
  // 1 / (1 + d^2 / 4) = 1/2 there: half the diffuse and specular of the unit headlight.
  Light point;
  point.positional = true;
  point.position = glm::dvec3(0.0, 0.0, 2.6);
  point.direction = glm::dvec3(0.0, 0.0, 1.0);
  point.attenuation = glm::dvec3(1.0, 0.0, 0.25);
  scene.settings.shading.lights = { point };
  const RenderResult lamp = scene.draw();
  const double expected = 0.1 * 1.0 + 0.5 * (0.7 * 1.0 + 0.3); // red channel: colour 1.0
  EXPECT_NEAR(lamp.image.rgba[4 * SphereScene::Centre], std::lround(std::min(1.0, expected) * 255), 2);
  point.coneAngle = 10.0; // a spot aimed away from the sphere (along +z): nothing lit
  point.direction = glm::dvec3(0.0, 0.0, -1.0);
  scene.settings.shading.lights = { point };
  EXPECT_EQ(scene.draw().image.rgba[4 * SphereScene::Centre], std::lround(0.1 * 255));
}
} // namespace
