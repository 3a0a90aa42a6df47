// The bundle of a rectangle's rays (RayBundle.h): never culls a box that a ray of the rectangle
// meets (each ray's own slab test), for pinhole and projected, perspective and parallel cameras,
// in the index space of a volume with an offset origin and unequal spacings; culls boxes clear
// of the rays.
#include "TestCameras.h"

#include "kernels/RayBundle.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace
{
using namespace isokd;

struct Rectangle
{
  int x0, y0, x1, y1; ///< pixels [x0, x1) x [y0, y1)
};

TEST(RayBundle, CullsOnlyBoxesNoRayOfTheRectangleMeets)
{
  const int width = 96, height = 64;
  const glm::dvec3 volumeOrigin(-3.7, 1.3, -2.1), spacing(0.37, 0.51, 0.29);
  const glm::dvec3 inverseSpacing = 1.0 / spacing;
  // Rectangles of the frame's groups, partial ones, a single column, row and pixel.
  const std::vector<Rectangle> rectangles = { { 0, 0, 32, 32 }, { 32, 32, 64, 64 }, { 64, 0, 96, 32 },
    { 40, 10, 41, 42 }, { 5, 20, 37, 21 }, { 70, 50, 71, 51 }, { 17, 3, 50, 60 } };
  std::mt19937 random(7);
  for (const bool parallel : { false, true })
  {
    for (const bool projected : { false, true })
    {
      SCOPED_TRACE(std::string(parallel ? "parallel" : "perspective") + (projected ? ", projected" : ", pinhole"));
      const Camera camera = isokd::testing::obliqueCamera(parallel);
      const glm::dmat4 view = glm::lookAt(camera.position, camera.focalPoint, camera.viewUp);
      const glm::dmat4 projection = isokd::testing::offAxisProjection(parallel);
      const RayGenerator rays = projected ? RayGenerator(camera, width, height, glm::inverse(projection * view))
                                          : RayGenerator(camera, width, height);
      ASSERT_EQ(rays.parallel(), parallel);
      auto indexRay = [&](int x, int y) { return IndexRay(rays.ray(x, y), volumeOrigin, inverseSpacing); };
      for (const Rectangle& r : rectangles)
      {
        SCOPED_TRACE(std::to_string(r.x0) + "," + std::to_string(r.y0) + " to " + std::to_string(r.x1) + "," +
          std::to_string(r.y1));
        const IndexRay corners[4] = { indexRay(r.x0, r.y0), indexRay(r.x1 - 1, r.y0), indexRay(r.x1 - 1, r.y1 - 1),
          indexRay(r.x0, r.y1 - 1) };
        const RayBundle bundle(corners, parallel);
        std::vector<IndexRay> pixels, edges;
        for (int y = r.y0; y < r.y1; ++y)
        {
          for (int x = r.x0; x < r.x1; ++x)
          {
            pixels.push_back(indexRay(x, y));
            if (x == r.x0 || y == r.y0 || x == r.x1 - 1 || y == r.y1 - 1)
            {
              edges.push_back(pixels.back());
            }
          }
        }
        // Small boxes of cells around points of the rays on the rectangle's edges (where the
        // planes pass), some met by a ray and some only near one; and boxes anywhere.
        const int boxes = 3000;
        int met = 0, culled = 0;
        for (int n = 0; n < boxes; ++n)
        {
          CellBox box;
          if (n % 4 != 3)
          {
            const IndexRay& ray = edges[random() % edges.size()];
            const glm::dvec3 p = ray.at(std::uniform_real_distribution<double>(0.0, 60.0)(random));
            for (int a = 0; a < 3; ++a)
            {
              box.lo[a] = int(std::floor(p[a])) + int(random() % 4) - 2;
              box.hi[a] = box.lo[a] + 1 + int(random() % 2);
            }
          }
          else
          {
            for (int a = 0; a < 3; ++a)
            {
              box.lo[a] = int(random() % 120) - 60;
              box.hi[a] = box.lo[a] + 1 + int(random() % 8);
            }
          }
          bool hit = false;
          for (const IndexRay& ray : pixels)
          {
            double t0 = 0.0, t1 = Infinity;
            hit = hit || clipToCellBox(ray, box, t0, t1);
          }
          const bool mayMeet = bundle.mayMeet(box);
          met += hit;
          culled += !mayMeet;
          if (hit && !mayMeet)
          {
            ADD_FAILURE() << "culled a box a ray meets: " << box.lo[0] << "," << box.lo[1] << "," << box.lo[2] << " to "
                          << box.hi[0] << "," << box.hi[1] << "," << box.hi[2];
            break;
          }
        }
        // The boxes hold both kinds, and the bundle culls many of those its rays miss (a thin
        // rectangle's wedge the fewest; a single pixel has no planes: it culls nothing).
        EXPECT_GT(met, 300);
        if (pixels.size() == 1)
        {
          EXPECT_EQ(culled, 0);
        }
        else
        {
          EXPECT_GT(3 * culled, boxes - met);
        }
      }
    }
  }
}

} // namespace
