// Settings a hostile caller passes that once crashed the process or gave a silently wrong
// picture: thread counts beyond what OpenMP can create, tile sizes near INT_MAX, non-finite
// shading parameters, projective volume matrices and spacings outside the traceable range.
#include "TestVolumes.h"

#include "isokd/RayCaster.h"
#include "isokd/Threads.h"

#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <limits>

namespace
{
using namespace isokd;
using isokd::testing::OwnedVolume;

/// A ball of radius 0.6 around the centre of [-1, 1]^3 sampled on n^3 points, scaled by `scale`.
OwnedVolume<float> ball(int n, double scale = 1.0)
{
  const double h = 2.0 / (n - 1);
  OwnedVolume<float> v({ n, n, n }, glm::dvec3(h * scale), glm::dvec3(-scale));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        v.at(i, j, k) = float(glm::length(glm::dvec3(i, j, k) * h - 1.0));
  return v;
}

RenderSettings ballSettings()
{
  RenderSettings settings;
  settings.width = 70;
  settings.height = 50;
  settings.surfaces = { { 0.6, glm::dvec3(1.0, 0.8, 0.6) } };
  return settings;
}

RenderResult renderBall(const OwnedVolume<float>& v, const RenderSettings& settings)
{
  const KdTree tree(v.view, KdTreeOptions{});
  Camera camera;
  camera.resetToBounds(v.view.boundsMin(), v.view.boundsMax());
  camera.elevation(30);
  return render(v.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings);
}

TEST(HostileSettings, ThreadCountsAreCappedAtMaxThreads)
{
  EXPECT_GE(maxThreads(), std::min(256, omp_get_thread_limit()));
  EXPECT_LE(maxThreads(), omp_get_thread_limit());
  EXPECT_EQ(resolveThreads(100000), maxThreads());
  EXPECT_EQ(resolveThreads(INT_MAX), maxThreads());
  EXPECT_EQ(resolveThreads(1), 1);
  // Before the cap, 100000 threads crashed inside the OpenMP runtime (tree build and frame).
  const OwnedVolume<float> v = ball(12);
  KdTreeOptions huge;
  huge.threads = 100000;
  const KdTree one(v.view, KdTreeOptions{}), many(v.view, huge);
  EXPECT_EQ(one.nodes().size(), many.nodes().size());
  RenderSettings settings = ballSettings();
  settings.threads = 1;
  const RenderResult a = renderBall(v, settings);
  settings.threads = 100000;
  const RenderResult b = renderBall(v, settings);
  ASSERT_GT(a.statistics.hits, 100);
  EXPECT_EQ(a.image.rgba, b.image.rgba);
  EXPECT_EQ(a.image.depth, b.image.depth);
}

TEST(HostileSettings, TileSizesNearIntMaxTraceTheWholeImage)
{
  // (tileSize + 31) once overflowed to a negative tile: nothing traced, a blank image.
  const OwnedVolume<float> v = ball(12);
  for (const bool packets : { true, false })
  {
    RenderSettings settings = ballSettings();
    settings.coherentPackets = packets;
    const RenderResult expected = renderBall(v, settings);
    ASSERT_GT(expected.statistics.hits, 100);
    for (const int tile : { INT_MAX, INT_MAX - 1, INT_MAX - 31, 1 << 30, 71 })
    {
      settings.tileSize = tile;
      const RenderResult result = renderBall(v, settings);
      EXPECT_EQ(result.statistics.hits, expected.statistics.hits) << tile;
      EXPECT_EQ(result.image.rgba, expected.image.rgba) << tile;
    }
  }
}

TEST(HostileSettings, NonFiniteShadingParametersAreRefused)
{
  // A NaN specular power once gave black pixels.
  const OwnedVolume<float> v = ball(8);
  for (double Shading::*parameter :
    { &Shading::ambient, &Shading::diffuse, &Shading::specular, &Shading::specularPower })
  {
    for (const double bad : { std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity() })
    {
      RenderSettings settings = ballSettings();
      settings.shading.*parameter = bad;
      EXPECT_THROW(renderBall(v, settings), InvalidInput);
    }
  }
}

TEST(HostileSettings, ProjectiveVolumeMatricesAreRefused)
{
  const OwnedVolume<float> v = ball(8);
  RenderSettings settings = ballSettings();
  glm::dmat4 projective(1.0);
  projective[3][3] = 2.0;
  settings.scene.worldToVolume = projective;
  EXPECT_THROW(renderBall(v, settings), InvalidInput);
  projective = glm::dmat4(1.0);
  projective[0][3] = 0.5;
  settings.scene.worldToVolume = projective;
  EXPECT_THROW(renderBall(v, settings), InvalidInput);
  glm::dmat4 affine(2.0);
  affine[3] = glm::dvec4(0.1, 0.2, 0.3, 1.0);
  settings.scene.worldToVolume = affine;
  EXPECT_NO_THROW(renderBall(v, settings));
}

TEST(HostileSettings, SpacingsOutsideTheTraceableRangeAreRefused)
{
  // Spacings at the ends of the accepted range draw the same ball as spacing 1 (the camera is
  // framed by the bounds); beyond them the frame's arithmetic under- or overflows, and a blank
  // image was once returned with no error.
  const RenderResult plain = renderBall(ball(12), ballSettings());
  ASSERT_GT(plain.statistics.hits, 100);
  for (const double scale : { MinSpacing * 8.0, MaxSpacing / 8.0 })
  {
    const RenderResult scaled = renderBall(ball(12, scale), ballSettings());
    EXPECT_NEAR(double(scaled.statistics.hits), double(plain.statistics.hits), 4.0) << scale;
  }
  for (const double scale : { MinSpacing / 100.0, MaxSpacing * 100.0, 1e-300, 1e300 })
  {
    EXPECT_THROW(renderBall(ball(12, scale), ballSettings()), InvalidInput) << scale;
  }
}

} // namespace
