// Bad input: each case gets defined behaviour (an InvalidInput with a readable message or a
// well-defined image), never a crash.
#include "TestVolumes.h"

#include "isokd/AnalyticFields.h"
#include "isokd/RayCaster.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using namespace isokd;
using isokd::testing::OwnedVolume;

Camera lookingAt(const VolumeView& v)
{
  Camera camera;
  camera.resetToBounds(v.boundsMin(), v.boundsMax());
  return camera;
}

RenderSettings oneSurface(double iso)
{
  RenderSettings s;
  s.width = s.height = 32;
  s.surfaces = { { iso, glm::dvec3(1.0) } };
  return s;
}

template<class F>
std::string messageOf(F&& f)
{
  try
  {
    f();
  }
  catch (const InvalidInput& e)
  {
    return e.what();
  }
  return "(no exception)";
}

TEST(BadInput, EmptyVolume)
{
  OwnedVolume<float> empty({ 0, 0, 0 });
  EXPECT_NE(messageOf([&] { empty.view.validate(); }).find("at least 2"), std::string::npos);
  EXPECT_THROW(KdTree(empty.view, KdTreeOptions{}), InvalidInput);
  EXPECT_THROW(MacroCellGrid(empty.view, 4), InvalidInput);
  VolumeView none;
  none.dimensions = { 4, 4, 4 };
  EXPECT_NE(messageOf([&] { none.validate(); }).find("no scalars"), std::string::npos);
}

TEST(BadInput, FewerThanTwoPointsOnAnAxis)
{
  OwnedVolume<float> flat({ 8, 8, 1 });
  const std::string message = messageOf(
    [&] {
      render(flat.view, { Acceleration::None, nullptr, nullptr }, Camera{}, oneSurface(0.0));
    });
  EXPECT_NE(message.find("axis z"), std::string::npos) << message;
}

TEST(BadInput, ZeroOrNonFiniteSpacing)
{
  for (glm::dvec3 spacing : { glm::dvec3(1, 0, 1), glm::dvec3(1, INFINITY, 1), glm::dvec3(NAN, 1, 1) })
  {
    OwnedVolume<float> v({ 4, 4, 4 }, spacing);
    EXPECT_NE(messageOf([&] { v.view.validate(); }).find("spacing"), std::string::npos);
    EXPECT_THROW(KdTree(v.view, KdTreeOptions{}), InvalidInput);
  }
}

TEST(BadInput, NaNScalarsAreHoles)
{
  FloatVolume sphere = sphereDistanceVolume(24, glm::dvec3(0.0), 0.6);
  // The half x < 0 becomes NaN: hits may only lie in cells whose corners are all finite.
  for (int k = 0; k < 24; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 12; ++i)
        sphere.scalars[i + 24 * (j + 24 * k)] = NAN;
  KdTree tree(sphere.view, KdTreeOptions{});
  RenderSettings settings = oneSurface(0.0);
  settings.width = settings.height = 48;
  Camera camera = lookingAt(sphere.view);
  const RenderResult r = render(sphere.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings);
  const RenderResult brute = render(sphere.view, { Acceleration::None, nullptr, nullptr }, camera, settings);
  EXPECT_EQ(r.image.rgba, brute.image.rgba);
  EXPECT_GT(r.statistics.hits, 0);
  const ValueRange range = computeValueRange(sphere.view);
  EXPECT_FALSE(range.empty);
  EXPECT_TRUE(std::isfinite(range.min) && std::isfinite(range.max));

  // All NaN: an empty range and an empty image.
  std::fill(sphere.scalars.begin(), sphere.scalars.end(), NAN);
  EXPECT_TRUE(computeValueRange(sphere.view).empty);
  KdTree holes(sphere.view, KdTreeOptions{});
  const RenderResult none = render(sphere.view, { Acceleration::KdTree, nullptr, &holes }, camera, settings);
  EXPECT_EQ(none.statistics.hits, 0);
}

TEST(BadInput, IsoValueOutsideTheRangeGivesAnEmptyImage)
{
  const FloatVolume sphere = sphereDistanceVolume(16, glm::dvec3(0.0), 0.5);
  KdTree tree(sphere.view, KdTreeOptions{});
  RenderSettings settings = oneSurface(100.0);
  settings.background = glm::dvec3(0.2);
  const RenderResult r =
    render(sphere.view, { Acceleration::KdTree, nullptr, &tree }, lookingAt(sphere.view), settings);
  EXPECT_EQ(r.statistics.hits, 0);
  EXPECT_EQ(r.statistics.counters.intersectCalls, 0);
  for (std::size_t p = 0; p < r.image.depth.size(); ++p)
  {
    ASSERT_TRUE(std::isinf(r.image.depth[p]));
    ASSERT_EQ(r.image.rgba[4 * p], 51);
  }
  EXPECT_THROW(render(sphere.view, { Acceleration::KdTree, nullptr, &tree }, lookingAt(sphere.view), oneSurface(NAN)),
    InvalidInput);
  RenderSettings noSurface = oneSurface(0.0);
  noSurface.surfaces.clear();
  EXPECT_THROW(
    render(sphere.view, { Acceleration::KdTree, nullptr, &tree }, lookingAt(sphere.view), noSurface), InvalidInput);
}

TEST(BadInput, CameraInsideTheVolume)
{
  // From the centre of a sphere of radius 0.6 every pixel sees the sphere at distance ~0.6.
  const FloatVolume sphere = sphereDistanceVolume(32, glm::dvec3(0.0), 0.6);
  KdTree tree(sphere.view, KdTreeOptions{});
  Camera camera;
  camera.position = glm::dvec3(0.0);
  camera.focalPoint = glm::dvec3(0.0, 0.0, -1.0);
  camera.viewAngle = 60.0;
  const RenderResult r = render(sphere.view, { Acceleration::KdTree, nullptr, &tree }, camera, oneSurface(0.0));
  EXPECT_EQ(r.statistics.hits, 32 * 32);
  for (float d : r.image.depth)
  {
    ASSERT_NEAR(d, 0.6, 5e-3);
  }
}

TEST(BadInput, BadCameraAndImageSize)
{
  const FloatVolume sphere = sphereDistanceVolume(8, glm::dvec3(0.0), 0.5);
  const Accelerator none{ Acceleration::None, nullptr, nullptr };
  RenderSettings zero = oneSurface(0.0);
  zero.width = 0;
  EXPECT_NE(
    messageOf([&] { render(sphere.view, none, lookingAt(sphere.view), zero); }).find("image size"), std::string::npos);
  Camera degenerate;
  degenerate.focalPoint = degenerate.position;
  EXPECT_NE(
    messageOf([&] { render(sphere.view, none, degenerate, oneSurface(0.0)); }).find("coincide"), std::string::npos);
  Camera upAlongView;
  upAlongView.viewUp = glm::dvec3(0.0, 0.0, 1.0);
  EXPECT_THROW(render(sphere.view, none, upAlongView, oneSurface(0.0)), InvalidInput);
  EXPECT_THROW(lookingAt(sphere.view).zoom(0.0), InvalidInput);
}

TEST(BadInput, MissingOrMismatchedStructure)
{
  const FloatVolume a = sphereDistanceVolume(8, glm::dvec3(0.0), 0.5);
  const FloatVolume b = sphereDistanceVolume(9, glm::dvec3(0.0), 0.5);
  KdTree treeOfB(b.view, KdTreeOptions{});
  EXPECT_THROW(
    render(a.view, { Acceleration::KdTree, nullptr, nullptr }, lookingAt(a.view), oneSurface(0.0)), InvalidInput);
  EXPECT_THROW(
    render(a.view, { Acceleration::KdTree, nullptr, &treeOfB }, lookingAt(a.view), oneSurface(0.0)), InvalidInput);
  KdTreeOptions badLeaf;
  badLeaf.leafSize = 0;
  EXPECT_THROW(KdTree(a.view, badLeaf), InvalidInput);
}
} // namespace
