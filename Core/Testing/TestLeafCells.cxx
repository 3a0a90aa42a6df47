// The masked leaf walk (LeafCells.h) against the 3-D DDA of walkCells: the same cells with the
// same [tIn, tOut] to the last bit, in the same order, and the masks against brute force.
#include "TestVolumes.h"

#include "isokd/LeafCells.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <tuple>
#include <vector>

namespace
{
using namespace isokd;
using Visit = std::tuple<CellIndex, double, double>;

TEST(LeafCells, MaskedWalkVisitsTheCellsOfTheDdaInItsOrder)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int rays = 0, cellsCompared = 0;
  for (int trial = 0; trial < 20000; ++trial)
  {
    CellBox box;
    for (int a = 0; a < 3; ++a)
    {
      box.lo[a] = int(unit(rng) * 20);
      box.hi[a] = box.lo[a] + 1 + int(unit(rng) * MaskedLeafSide);
    }
    // Origins outside and inside the box, directions of every octant (no zero component).
    Ray world;
    for (int a = 0; a < 3; ++a)
    {
      world.origin[a] = box.lo[a] - 1.0 + unit(rng) * (box.extent(a) + 2.0);
      world.direction[a] = (unit(rng) - 0.5) + (unit(rng) < 0.5 ? -1e-3 : 1e-3);
    }
    // Half the rays start (tMin) or stop (tMax) inside the box, as after opaque geometry or a
    // translucent layer.
    if (trial % 2)
    {
      world.tMin = unit(rng) * 2.0;
      world.tMax = world.tMin + unit(rng) * 4.0;
    }
    const IndexRay ray(world, glm::dvec3(0.0), glm::dvec3(1.0));
    double t0 = ray.tMin, t1 = ray.tMax;
    if (!clipToCellBox(ray, box, t0, t1))
    {
      continue;
    }
    ++rays;
    std::vector<Visit> dda, masked;
    // The cells the cell test examines: a part of [tIn, tOut] in [t0, t1]. Cells touched only
    // at an edge or a corner (tIn == tOut) may come in another order.
    auto record = [t0, t1](std::vector<Visit>& into)
    {
      return [&into, t0, t1](const CellIndex& c, double tIn, double tOut)
      {
        if (tIn < tOut && std::max(tIn, t0) <= std::min(tOut, t1))
        {
          into.emplace_back(c, tIn, tOut);
        }
        return false;
      };
    };
    walkCells(ray, box, t0, t1, record(dda));
    walkMaskedCells(ray, box, t0, t1, ~std::uint64_t(0), record(masked));
    ASSERT_EQ(dda, masked) << "trial " << trial;
    cellsCompared += int(dda.size());
  }
  EXPECT_GT(rays, 5000);
  EXPECT_GT(cellsCompared, rays + rays / 2);
}

TEST(LeafCells, WalkStopsAtTheFirstAcceptedCellAndSkipsUnmarkedOnes)
{
  const CellBox box{ { 4, 4, 4 }, { 8, 8, 8 } };
  Ray world;
  world.origin = glm::dvec3(0.0, 6.25, 6.5);
  world.direction = glm::dvec3(1.0, 1e-3, -1e-3); // along x through cells (4..7, 6, 6)
  const IndexRay ray(world, glm::dvec3(0.0), glm::dvec3(1.0));
  double t0 = 0.0, t1 = Infinity;
  ASSERT_TRUE(clipToCellBox(ray, box, t0, t1));
  const auto bit = [](int x, int y, int z) { return std::uint64_t(1) << (x + 4 * y + 16 * z); };
  std::vector<int> xs;
  const bool found = walkMaskedCells(ray, box, t0, t1, bit(1, 2, 2) | bit(3, 2, 2) | bit(2, 0, 0),
    [&](const CellIndex& c, double tIn, double tOut)
    {
      xs.push_back(c[0]);
      EXPECT_EQ(6, c[1]);
      EXPECT_EQ(6, c[2]);
      EXPECT_EQ(double(c[0]), tIn);
      EXPECT_EQ(double(c[0] + 1), tOut);
      return true;
    });
  EXPECT_TRUE(found);
  EXPECT_EQ(std::vector<int>{ 5 }, xs);
}

template<class T>
class LeafCellMaskTypes : public ::testing::Test
{
};
TYPED_TEST_SUITE(LeafCellMaskTypes, isokd::testing::AllScalarTypes);

TYPED_TEST(LeafCellMaskTypes, MaskMarksExactlyTheCellsTheCellTestWouldExamine)
{
  // A noisy ramp along x over half the type's range: some cells hold an iso-value, most not.
  isokd::testing::OwnedVolume<TypeParam> volume({ 9, 7, 6 });
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> noise(0.0, 0.3);
  const double top = std::is_integral_v<TypeParam> ? double(std::numeric_limits<TypeParam>::max()) / 2 : 1.0;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 9; ++i)
        volume.at(i, j, k) = TypeParam(top * (i + noise(rng)) / 9.0);
  if constexpr (std::is_floating_point_v<TypeParam>)
  {
    volume.at(3, 3, 2) = std::numeric_limits<TypeParam>::quiet_NaN(); // a hole: its 8 cells are never examined
  }
  const TypedVolume<TypeParam> typed(volume.view);
  const KdTree tree(volume.view, KdTreeOptions{});
  const CellBox box{ { 1, 2, 0 }, { 5, 5, 4 } };
  // Two iso-values that some, not all, cells hold: data values at two points.
  std::vector<double> iso = { double(volume.at(2, 3, 1)), double(volume.at(8, 4, 3)) };
  HitQuery query{ Acceleration::KdTree, nullptr, &tree, IntersectionMethod::Exact, iso.data(), 2 };
  LeafCellMasks masks(1);
  const std::uint64_t mask = masks.get(0, box, typed, query);
  EXPECT_EQ(mask, masks.get(0, box, typed, query)); // cached
  int marked = 0;
  for (int z = 0; z < 4; ++z)
  {
    for (int y = 0; y < 4; ++y)
    {
      for (int x = 0; x < 4; ++x)
      {
        const bool inside = x < box.extent(0) && y < box.extent(1) && z < box.extent(2);
        bool holds = false;
        if (inside)
        {
          double c[8];
          typed.loadCorners(box.lo[0] + x, box.lo[1] + y, box.lo[2] + z, c);
          const CornerRange r = cornerRange(c);
          holds = r.finite && ((r.min <= iso[0] && iso[0] <= r.max) || (r.min <= iso[1] && iso[1] <= r.max));
        }
        EXPECT_EQ(holds, bool(mask >> (x + 4 * y + 16 * z) & 1)) << x << " " << y << " " << z;
        marked += holds;
      }
    }
  }
  EXPECT_GT(marked, 0);
  EXPECT_LT(marked, int(box.cellCount()));
}

} // namespace
