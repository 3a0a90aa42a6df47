// CellMaskCache: the cell masks of a tree's iso-values kept by the caller between frames.
#include "isokd/AnalyticFields.h"
#include "isokd/CellMaskCache.h"
#include "isokd/RayCaster.h"

#include <gtest/gtest.h>

#include <cstring>

namespace
{
using namespace isokd;

RenderSettings settingsFor(double iso)
{
  RenderSettings s;
  s.width = 80;
  s.height = 72;
  s.surfaces = { IsoSurface{ iso, glm::dvec3(1.0, 0.8, 0.6), 1.0 } };
  return s;
}

Camera cameraFor(const VolumeView& v)
{
  Camera camera;
  camera.resetToBounds(v.boundsMin(), v.boundsMax());
  camera.elevation(25);
  camera.azimuth(35);
  camera.orthogonalizeViewUp();
  return camera;
}

void expectSameFrame(const RenderResult& a, const RenderResult& b)
{
  EXPECT_EQ(a.image.rgba, b.image.rgba);
  ASSERT_EQ(a.image.depth.size(), b.image.depth.size());
  EXPECT_EQ(std::memcmp(a.image.depth.data(), b.image.depth.data(), a.image.depth.size() * sizeof(float)), 0);
  EXPECT_EQ(a.statistics.counters.intersectCalls, b.statistics.counters.intersectCalls);
  EXPECT_EQ(a.statistics.counters.rayBoxTests, b.statistics.counters.rayBoxTests);
}

TEST(CellMaskCache, KeepsTheMasksOfOneTreeScalarsAndIsoValues)
{
  const FloatVolume ml = marschnerLobbVolume(33);
  const KdTree tree(ml.view, KdTreeOptions{}), other(ml.view, KdTreeOptions{});
  EXPECT_NE(tree.id(), other.id());
  const KdTree copy = tree;
  EXPECT_EQ(copy.id(), tree.id());
  CellMaskCache cache;
  const std::vector<double> iso = { 0.5 };
  const auto first = cache.masksFor(tree, ml.view.scalars, iso);
  EXPECT_EQ(cache.masksFor(tree, ml.view.scalars, iso), first);
  EXPECT_EQ(cache.masksFor(copy, ml.view.scalars, iso), first);
  const auto otherIso = cache.masksFor(tree, ml.view.scalars, { 0.4 });
  EXPECT_NE(otherIso, first);
  EXPECT_NE(cache.masksFor(other, ml.view.scalars, { 0.4 }), otherIso);
  const auto again = cache.masksFor(other, ml.view.scalars, { 0.4 });
  cache.clear();
  EXPECT_NE(cache.masksFor(other, ml.view.scalars, { 0.4 }), again);
}

TEST(CellMaskCache, FramesWithTheCacheAreTheFramesWithout)
{
  const FloatVolume ml = marschnerLobbVolume(41);
  const KdTree tree(ml.view, KdTreeOptions{});
  CellMaskCache cache;
  const Accelerator without{ Acceleration::KdTree, nullptr, &tree, nullptr };
  const Accelerator with{ Acceleration::KdTree, nullptr, &tree, &cache };
  const Camera camera = cameraFor(ml.view);
  // The second frame of each iso-value finds its masks filled by the first; switching the
  // iso-value must not reuse the other's.
  for (const double iso : { 0.5, 0.3, 0.5 })
  {
    const RenderResult alone = render(ml.view, without, camera, settingsFor(iso));
    EXPECT_GT(alone.statistics.hits, 500);
    for (int frame = 0; frame < 2; ++frame)
    {
      expectSameFrame(alone, render(ml.view, with, camera, settingsFor(iso)));
    }
  }
}

} // namespace
