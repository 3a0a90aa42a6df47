// The masked leaf walk (LeafCells.h) against the 3-D DDA of walkCells: the same cells with the
// same [tIn, tOut] to the last bit, in the same order, and the block masks against brute force.
#include "TestVolumes.h"

#include "isokd/AnalyticFields.h"
#include "isokd/KdTree.h"

#include "kernels/LeafCells.h"

#include <glm/geometric.hpp>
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
      box.hi[a] = box.lo[a] + 1 + int(unit(rng) * 10); // leaves of 1 to 10 cells, anywhere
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
    // The cells the cell test examines: a part of [tIn, tOut] in [t0, t1] (the masked walk
    // culls the others by the ray's own plane products).
    auto record = [t0, t1](std::vector<Visit>& into)
    {
      return [&into, t0, t1](const CellIndex& c, double tIn, double tOut)
      {
        EXPECT_LT(tIn, tOut) << "a cell the ray only touches";
        if (std::max(tIn, t0) <= std::min(tOut, t1))
        {
          into.emplace_back(c, tIn, tOut);
        }
        return false;
      };
    };
    walkCells(ray, box, t0, t1, record(dda));
    const int octant = (ray.direction[0] < 0 ? 1 : 0) | (ray.direction[1] < 0 ? 2 : 0) | (ray.direction[2] < 0 ? 4 : 0);
    forEachBlock(box, octant,
      [&](const CellIndex& block, const CellBox& part)
      {
        const CellIndex origin{ BlockSide * block[0], BlockSide * block[1], BlockSide * block[2] };
        double p0 = ray.tMin, p1 = ray.tMax;
        if (clipToCellBox(ray, part, p0, p1))
        {
          walkMaskedCells(ray, BlockPart(origin, part, ray.origin), p0, p1, blockCells(origin, part), record(masked));
        }
        return false;
      });
    ASSERT_EQ(dda, masked) << "trial " << trial;
    cellsCompared += int(dda.size());
  }
  EXPECT_GT(rays, 5000);
  EXPECT_GT(cellsCompared, rays + rays / 2);
}

TEST(LeafCells, BlocksComeInTheRaysOrderAndWalksStopAtTheFirstAcceptedCell)
{
  // A leaf of 2 x 1 x 1 blocks (and a third, partial, along x); marked: cells x = 2 (block 0)
  // and 5 (block 1) on the rays' row, and one cell off it.
  const CellBox box{ { 1, 4, 4 }, { 9, 8, 8 } };
  const auto bit = [](int x, int y, int z) { return std::uint64_t(1) << (x + 4 * y + 16 * z); };
  const std::uint64_t marks[3] = { bit(2, 2, 2) | bit(3, 0, 0), bit(1, 2, 2), 0 };
  for (const double dx : { 1.0, -1.0 })
  {
    Ray world;
    world.origin = glm::dvec3(dx > 0 ? -2.0 : 12.0, 6.25, 6.5);
    world.direction = glm::dvec3(dx, 1e-3, -1e-3); // along x through cells (1..8, 6, 6)
    const IndexRay ray(world, glm::dvec3(0.0), glm::dvec3(1.0));
    std::vector<int> blocks, xs;
    forEachBlock(box, dx > 0 ? 4 : 5,
      [&](const CellIndex& block, const CellBox& part)
      {
        blocks.push_back(block[0]);
        EXPECT_EQ(1, block[1]);
        EXPECT_EQ(1, block[2]);
        EXPECT_EQ(std::max(1, 4 * block[0]), part.lo[0]);
        EXPECT_EQ(std::min(9, 4 * block[0] + 4), part.hi[0]);
        const CellIndex origin{ 4 * block[0], 4, 4 };
        double t0 = 0.0, t1 = Infinity;
        EXPECT_TRUE(clipToCellBox(ray, part, t0, t1));
        return walkMaskedCells(ray, BlockPart(origin, part, ray.origin), t0, t1,
          marks[block[0]] & blockCells(origin, part),
          [&](const CellIndex& c, double tIn, double tOut)
          {
            xs.push_back(c[0]);
            EXPECT_EQ(6, c[1]);
            EXPECT_EQ(6, c[2]);
            EXPECT_EQ(dx > 0 ? c[0] + 2.0 : 11.0 - c[0], tIn);
            EXPECT_EQ(dx > 0 ? c[0] + 3.0 : 12.0 - c[0], tOut);
            return true;
          });
      });
    EXPECT_EQ(dx > 0 ? std::vector<int>({ 0 }) : std::vector<int>({ 2, 1 }), blocks);
    EXPECT_EQ(std::vector<int>{ dx > 0 ? 2 : 5 }, xs);
  }
  // The bits of a part: cells x >= 1 of block 0, all y and z.
  EXPECT_EQ(0xEEEEEEEEEEEEEEEEull, blockCells({ 0, 4, 4 }, CellBox{ { 1, 4, 4 }, { 4, 8, 8 } }));
}

TEST(LeafCells, MarkedBoxIsTheBoundingBoxOfTheMarkedCells)
{
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 2000; ++trial)
  {
    // Sparse and dense masks.
    std::uint64_t mask = rng() & (trial % 2 ? rng() & rng() : ~std::uint64_t(0));
    mask = mask ? mask : 1;
    const CellIndex origin{ 4 * (trial % 5), 8, 4 * (trial % 3) };
    CellBox expected{ { 99, 99, 99 }, { -1, -1, -1 } };
    for (int bit = 0; bit < 64; ++bit)
    {
      if (mask >> bit & 1)
      {
        const int c[3] = { bit & 3, bit >> 2 & 3, bit >> 4 };
        for (int a = 0; a < 3; ++a)
        {
          expected.lo[a] = std::min(expected.lo[a], origin[a] + c[a]);
          expected.hi[a] = std::max(expected.hi[a], origin[a] + c[a] + 1);
        }
      }
    }
    const CellBox box = markedBox(origin, mask);
    ASSERT_EQ(box.lo, expected.lo) << std::hex << mask;
    ASSERT_EQ(box.hi, expected.hi) << std::hex << mask;
  }
}

template<class T>
class CellBlockMaskTypes : public ::testing::Test
{
};
TYPED_TEST_SUITE(CellBlockMaskTypes, isokd::testing::AllScalarTypes);

TYPED_TEST(CellBlockMaskTypes, MaskMarksExactlyTheCellsTheCellTestWouldExamine)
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
  // Two iso-values that some, not all, cells hold: data values at two points.
  std::vector<double> iso = { double(volume.at(2, 3, 1)), double(volume.at(8, 4, 3)) };
  const HitQuery query({ Acceleration::KdTree, nullptr, &tree }, IntersectionMethod::Exact, iso);
  const CellBox cells = volume.view.cells(); // 8 x 6 x 5: 2 x 2 x 2 blocks, the last ones partial
  CellBlockMasks masks(cells);
  int marked = 0;
  for (int bz = 0; bz < 2; ++bz)
  {
    for (int by = 0; by < 2; ++by)
    {
      for (int bx = 0; bx < 2; ++bx)
      {
        const std::uint64_t mask = masks.get(bx, by, bz, typed, query);
        EXPECT_EQ(mask, masks.get(bx, by, bz, typed, query)); // cached
        for (int bit = 0; bit < 64; ++bit)
        {
          const int x = 4 * bx + (bit & 3), y = 4 * by + (bit >> 2 & 3), z = 4 * bz + (bit >> 4);
          bool holds = false;
          if (x < cells.hi[0] && y < cells.hi[1] && z < cells.hi[2])
          {
            double c[8];
            typed.loadCorners(x, y, z, c);
            const CornerRange r = cornerRange(c);
            holds = r.finite && ((r.min <= iso[0] && iso[0] <= r.max) || (r.min <= iso[1] && iso[1] <= r.max));
          }
          EXPECT_EQ(holds, bool(mask >> bit & 1)) << x << " " << y << " " << z;
          marked += holds;
        }
      }
    }
  }
  EXPECT_GT(marked, 0);
  EXPECT_LT(marked, int(cells.cellCount()));
}

} // namespace

namespace occlusion
{
/// findFirstHitThroughMasks against findFirstHit (the kD-tree with the 3-D DDA in its leaves)
/// for `rays` random rays through `field` at `iso`: the same hits to the last bit, and the same
/// intersect calls where no ray starts on a cell face. Returns the rays that hit.
int expectSameFirstHits(const FloatVolume& field, const KdTreeOptions& options, double iso, int rays, unsigned seed)
{
  const KdTree tree(field.view, options);
  HitQuery query(Accelerator{ Acceleration::KdTree, nullptr, &tree }, IntersectionMethod::Exact, { iso });
  CellBlockMasks masks(tree.rootBox());
  HitQuery masked = query;
  masked.blockMasks = &masks;
  const TypedVolume<float> volume(field.view);
  const CellBox cells = field.view.cells();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int hits = 0;
  for (int n = 0; n < rays; ++n)
  {
    // From anywhere in or around the volume (as occlusion rays start on the surface inside it),
    // some of them short (ambient-occlusion rays, positional lights).
    Ray world;
    for (int a = 0; a < 3; ++a)
    {
      world.origin[a] = -2.0 + unit(rng) * (cells.hi[a] + 4.0);
      world.direction[a] = (unit(rng) - 0.5) + (unit(rng) < 0.5 ? -1e-3 : 1e-3);
    }
    world.direction = glm::normalize(world.direction);
    world.tMax = n % 3 ? Infinity : 1.0 + 8.0 * unit(rng);
    const IndexRay ray(world, glm::dvec3(0.0), glm::dvec3(1.0));
    TraversalCounters dda, throughMasks;
    const Hit expected = findFirstHit(volume, cells, ray, query, dda);
    const Hit hit = findFirstHitThroughMasks(volume, cells, ray, masked, throughMasks);
    EXPECT_EQ(expected.found, hit.found) << "ray " << n;
    if (expected.found && hit.found)
    {
      EXPECT_EQ(expected.t, hit.t) << "ray " << n;
      EXPECT_EQ(expected.cell, hit.cell) << "ray " << n;
      EXPECT_EQ(expected.local, hit.local) << "ray " << n;
      EXPECT_EQ(expected.isoIndex, hit.isoIndex) << "ray " << n;
    }
    EXPECT_EQ(dda.intersectCalls, throughMasks.intersectCalls) << "ray " << n;
    EXPECT_LE(throughMasks.cellsVisited, dda.cellsVisited) << "ray " << n;
    hits += hit.found;
  }
  return hits;
}
} // namespace occlusion

TEST(LeafCells, OcclusionRaysThroughMasksGetTheHitsOfTheDda)
{
  // Midpoint trees (leaves of 8 and of 5 cells: not aligned to the blocks) and an SAH tree
  // (leaves anywhere), on a smooth field with many folds.
  const FloatVolume ml = marschnerLobbVolume(41);
  KdTreeOptions midpoint, odd, sah;
  odd.leafSize = 5;
  sah.policy = SplitPolicy::SurfaceAreaHeuristic;
  sah.isoValue = 0.5;
  for (const KdTreeOptions& options : { midpoint, odd, sah })
  {
    EXPECT_GT(occlusion::expectSameFirstHits(ml, options, 0.5, 3000, 7), 500);
  }
  // Rays starting exactly on cell faces, as occlusion rays go on behind their start cell: the
  // same hits (a touched cell's empty interval holds none).
  const KdTree tree(ml.view, midpoint);
  HitQuery query(Accelerator{ Acceleration::KdTree, nullptr, &tree }, IntersectionMethod::Exact, { 0.5 });
  CellBlockMasks masks(tree.rootBox());
  HitQuery masked = query;
  masked.blockMasks = &masks;
  const TypedVolume<float> volume(ml.view);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int hits = 0;
  for (int n = 0; n < 2000; ++n)
  {
    Ray world;
    world.origin = glm::dvec3(double(1 + int(unit(rng) * 38)), 1.0 + unit(rng) * 38.0, 1.0 + unit(rng) * 38.0);
    world.direction = glm::normalize(glm::dvec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5) + 1e-3);
    const IndexRay ray(world, glm::dvec3(0.0), glm::dvec3(1.0));
    TraversalCounters counters;
    const Hit expected = findFirstHit(volume, ml.view.cells(), ray, query, counters);
    const Hit hit = findFirstHitThroughMasks(volume, ml.view.cells(), ray, masked, counters);
    ASSERT_EQ(expected.found, hit.found) << "ray " << n;
    if (hit.found)
    {
      EXPECT_EQ(expected.t, hit.t) << "ray " << n;
      ++hits;
    }
  }
  EXPECT_GT(hits, 500);
}
