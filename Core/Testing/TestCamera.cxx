// The camera: vtkCamera's ResetCamera, Azimuth, Elevation and OrthogonalizeViewUp; the rays of
// a full projection.
#include "KernelsPerIsa.h"
#include "TestCameras.h"

#include "isokd/Camera.h"
#include "isokd/Types.h"
#include "kernels/BlockOfRays.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

namespace
{
using namespace isokd;

TEST(Camera, ResetCameraMatchesVtkFormula)
{
  // vtkRenderer::ResetCamera: distance = radius / sin(viewAngle / 2) along the old normal.
  Camera camera;
  camera.resetToBounds(glm::dvec3(-1.0, -2.0, 0.0), glm::dvec3(3.0, 2.0, 2.0));
  const double radius = 0.5 * std::sqrt(16.0 + 16.0 + 4.0);
  EXPECT_NEAR(glm::length(camera.position - glm::dvec3(1.0, 0.0, 1.0)), radius / std::sin(M_PI / 12.0), 1e-12);
  EXPECT_NEAR(camera.position.x, 1.0, 1e-12);
  EXPECT_EQ(camera.focalPoint, glm::dvec3(1.0, 0.0, 1.0));
  // Azimuth 90 about +y carries the +z view direction to +x.
  camera.azimuth(90.0);
  EXPECT_NEAR(camera.position.x - 1.0, radius / std::sin(M_PI / 12.0), 1e-9);
  EXPECT_NEAR(camera.position.z, 1.0, 1e-9);
  // Elevation 90 then orthogonalizeViewUp looks straight down.
  camera.elevation(90.0);
  camera.orthogonalizeViewUp();
  EXPECT_NEAR(camera.position.y, radius / std::sin(M_PI / 12.0), 1e-9);
  EXPECT_NEAR(glm::dot(camera.viewUp, glm::normalize(camera.position - camera.focalPoint)), 0.0, 1e-12);
}

TEST(Camera, ProjectedRaysAreThoseOfTheInverseProjectionToTheLastBit)
{
  // RayGenerator keeps the parts of glm's matrix-vector product per column and row; each ray
  // must be the one from the whole product per pixel.
  const int width = 37, height = 23;
  for (const bool parallel : { false, true })
  {
    const Camera camera = isokd::testing::obliqueCamera(parallel);
    const glm::dmat4 view = glm::lookAt(camera.position, camera.focalPoint, camera.viewUp);
    const glm::dmat4 projection = isokd::testing::offAxisProjection(parallel);
    const glm::dmat4 clipToWorld = glm::inverse(projection * view);
    const RayGenerator rays(camera, width, height, clipToWorld);
    for (int y = 0; y < height; y += 3)
    {
      for (int x = 0; x < width; x += 2)
      {
        const double u = 2.0 * (x + 0.5) / width - 1.0, v = 2.0 * (y + 0.5) / height - 1.0;
        const glm::dvec4 farPoint = clipToWorld * glm::dvec4(u, v, 1.0, 1.0);
        const glm::dvec4 nearPoint = clipToWorld * glm::dvec4(u, v, -1.0, 1.0);
        const glm::dvec3 origin = parallel ? glm::dvec3(nearPoint) / nearPoint.w : camera.position;
        const glm::dvec3 direction = glm::normalize(glm::dvec3(farPoint) / farPoint.w - origin);
        const Ray ray = rays.ray(x, y);
        for (int a = 0; a < 3; ++a)
        {
          EXPECT_EQ(origin[a], ray.origin[a]) << x << "," << y << " axis " << a;
          EXPECT_EQ(direction[a], ray.direction[a]) << x << "," << y << " axis " << a;
        }
      }
    }
  }
}

TEST(Camera, ABlockTakesEachPixelOnceInSquaresOfFourWhenItsSidesAreEven)
{
  for (int w = 1; w <= 8; ++w)
  {
    for (int h = 1; h <= 8; ++h)
    {
      std::vector<std::pair<int, int>> pixels;
      forEachBlockPixel(w, h,
        [&](int n, int i, int j)
        {
          EXPECT_EQ(n, int(pixels.size())) << "entries in turn";
          pixels.emplace_back(i, j);
        });
      ASSERT_EQ(int(pixels.size()), w * h);
      std::vector<int> seen(w * h, 0);
      for (int n = 0; n < w * h; ++n)
      {
        const auto [i, j] = pixels[n];
        ASSERT_TRUE(i >= 0 && i < w && j >= 0 && j < h) << w << "x" << h << " entry " << n;
        ++seen[j * w + i];
        if (w % 2 == 0 && h % 2 == 0)
        {
          // Entries 4q .. 4q + 3: one 2x2 square (bottom left, bottom right, top left, top
          // right), the squares row by row.
          const int square = n / 4;
          EXPECT_EQ(i, 2 * (square % (w / 2)) + n % 2) << w << "x" << h << " entry " << n;
          EXPECT_EQ(j, 2 * (square / (w / 2)) + n % 4 / 2) << w << "x" << h << " entry " << n;
        }
        else
        {
          EXPECT_EQ(j * w + i, n) << w << "x" << h << " row by row";
        }
      }
      EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), w * h) << w << "x" << h;
    }
  }
}

TEST(Camera, BlocksOfRaysAreTheRaysOfTheirPixelsToTheLastBit)
{
  // blockOfRaysIn at each width of lanes against ray(), per pixel, for the four kinds of rays:
  // pinhole and projected, perspective and parallel; blocks of 1..9 columns and 1..7 rows from
  // several corners, so that whole groups of lanes, the last rays of a block, and both orders
  // of blockPixelOf (squares for even sides, else rows) run.
  const int width = 37, height = 11;
  Camera camera = isokd::testing::obliqueCamera();
  const glm::dmat4 view = glm::lookAt(camera.position, camera.focalPoint, camera.viewUp);
  using Block = std::function<void(const RayGenerator&, int, int, int, int, RaysByComponent&)>;
  std::vector<std::pair<std::string, Block>> widths = {
    { "2 lanes",
      [](const RayGenerator& g, int x, int y, int w, int h, RaysByComponent& out)
      { g.blockOfRaysIn<detail::Lanes2>(x, y, w, h, out); } },
    { "4 lanes",
      [](const RayGenerator& g, int x, int y, int w, int h, RaysByComponent& out)
      { g.blockOfRaysIn<detail::Lanes4>(x, y, w, h, out); } },
  };
#if defined(ISOKD_X86_KERNELS)
  if (widestInstructionSet() >= InstructionSet::Avx2)
  {
    widths.emplace_back("AVX2 kernel's lanes", isokd::testing::avx2::blockOfRays);
  }
  else
  {
    std::cout << "no AVX2 on this CPU: its kernel's rays are not checked\n";
  }
  if (widestInstructionSet() >= InstructionSet::Avx512)
  {
    widths.emplace_back("AVX-512 kernel's lanes", isokd::testing::avx512::blockOfRays);
  }
  else
  {
    std::cout << "no AVX-512 on this CPU: its kernel's rays are not checked\n";
  }
#endif
  int checked = 0;
  for (const bool parallel : { false, true })
  {
    for (const bool projected : { false, true })
    {
      camera.parallelProjection = parallel;
      const glm::dmat4 projection = isokd::testing::offAxisProjection(parallel);
      const RayGenerator rays = projected ? RayGenerator(camera, width, height, glm::inverse(projection * view))
                                          : RayGenerator(camera, width, height);
      for (const auto& [name, block] : widths)
      {
        for (int w = 1; w <= 9; ++w)
        {
          for (const int h : { 1, 4, 7 })
          {
            for (const auto& [x, y] : { std::pair(0, 0), std::pair(3, 2), std::pair(width - w, height - h) })
            {
              RaysByComponent out;
              block(rays, x, y, w, h, out);
              std::vector<std::pair<int, int>> pixels;
              forEachBlockPixel(w, h, [&](int, int i, int j) { pixels.emplace_back(i, j); });
              for (int n = 0; n < w * h; ++n, ++checked)
              {
                const auto [i, j] = pixels[n];
                const Ray expected = rays.ray(x + i, y + j), got = out.ray(n);
                for (int a = 0; a < 3; ++a)
                {
                  ASSERT_EQ(expected.origin[a], got.origin[a]) << name << " parallel " << parallel << " projected "
                                                               << projected << " pixel " << x + i << "," << y + j;
                  ASSERT_EQ(expected.direction[a], got.direction[a])
                    << name << " parallel " << parallel << " projected " << projected << " pixel " << x + i << ","
                    << y + j;
                }
              }
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, int(widths.size()) * 4 * 3 * 45 * 12); // widths, ray kinds, corners, sizes
}
} // namespace
