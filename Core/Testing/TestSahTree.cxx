// SAH and hybrid kD-trees: the summed-area table, the talk's three split cases, invariants,
// determinism, degenerate volumes, and traversal that stays exact for other iso-values.
#include "TreeChecks.h"

#include "isokd/AnalyticFields.h"
#include "isokd/Verification.h"
#include "kernels/SummedAreaTable.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace
{
using namespace isokd;
using isokd::testing::Accelerated;
using isokd::testing::OwnedVolume;
using isokd::testing::randomVolume;

KdTreeOptions sahOptions(double iso, SplitPolicy policy = SplitPolicy::SurfaceAreaHeuristic, int leafSize = 4)
{
  KdTreeOptions o;
  o.policy = policy;
  o.isoValue = iso;
  o.leafSize = leafSize;
  return o;
}

TEST(SummedAreaTable, BoxSumsEqualBruteForceCounts)
{
  const auto v = randomVolume<std::uint8_t>({ 21, 17, 13 }, 5);
  const TypedVolume<std::uint8_t> typed(v.view);
  std::mt19937 rng(3);
  for (double iso : { 10.0, 128.0, 250.0 })
  {
    const SummedAreaTable table(v.view, iso, 2);
    EXPECT_EQ(table.count(v.view.cells()), isokd::testing::bruteForceSurfaceCells(typed, v.view.cells(), iso));
    for (int n = 0; n < 300; ++n)
    {
      CellBox box;
      for (int a = 0; a < 3; ++a)
      {
        std::uniform_int_distribution<int> d(0, v.view.cells().hi[a]);
        int x = d(rng), y = d(rng);
        box.lo[a] = std::min(x, y);
        box.hi[a] = std::max(x, y);
      }
      ASSERT_EQ(table.count(box), isokd::testing::bruteForceSurfaceCells(typed, box, iso)) << "iso " << iso;
    }
  }
  EXPECT_EQ(SummedAreaTable(v.view, 128.0, 1).bytes(), std::int64_t(21 * 17 * 13 * sizeof(std::uint32_t)));
}

TEST(SahTree, NoSurfaceCellsMakesOneLeaf)
{
  OwnedVolume<float> v({ 40, 30, 20 });
  std::fill(v.scalars.begin(), v.scalars.end(), 5.0f);
  const KdTree tree(v.view, sahOptions(7.0));
  ASSERT_EQ(tree.nodes().size(), 1u);
  EXPECT_TRUE(tree.nodes()[0].isLeaf());
  EXPECT_EQ(tree.levels().base(), 5.0);
  EXPECT_EQ(tree.nodes()[0].low, 0);
  EXPECT_EQ(tree.nodes()[0].high, 0);
}

TEST(SahTree, OnlySurfaceCellsSplitsAtMidpoints)
{
  // Alternating 0/1 points: every cell holds iso 0.5, so the SAH tree is the midpoint tree.
  OwnedVolume<std::uint8_t> v({ 23, 18, 11 });
  for (int k = 0; k < 11; ++k)
    for (int j = 0; j < 18; ++j)
      for (int i = 0; i < 23; ++i)
        v.at(i, j, k) = std::uint8_t((i + j + k) % 2);
  const KdTree sah(v.view, sahOptions(0.5));
  const KdTree midpoint(v.view, sahOptions(0.5, SplitPolicy::Midpoint));
  ASSERT_EQ(sah.nodes().size(), midpoint.nodes().size());
  EXPECT_EQ(std::memcmp(sah.nodes().data(), midpoint.nodes().data(), sah.nodes().size() * sizeof(KdNode)), 0);
}

/// The cost of the talk's formula for one candidate split, by brute-force counting.
double bruteForceCost(SahCost formula, double sl, double sr, double cl, double cr)
{
  const double s = sl + sr, c = cl + cr;
  switch (formula)
  {
    case SahCost::A:
      return -(sl * sl / cl + sr * sr / cr) / s;
    case SahCost::B:
      return -(sl / cl + sr / cr) / c;
    case SahCost::C:
      return (sl * cl + sr * cr) / (c * s);
  }
  return 0.0;
}

TEST(SahTree, MixedNodesTakeTheLeastCostPlane)
{
  // A ball of surface in one corner of the box: the root split must be the plane of least
  // cost among all planes of all axes (first one on ties), for each of the three formulas.
  const FloatVolume sphere = sampleField({ 30, 24, 20 }, glm::dvec3(0.0), glm::dvec3(1.0),
    [](const glm::dvec3& p) { return glm::length(p - glm::dvec3(7.0, 15.0, 6.0)) - 4.5; });
  const TypedVolume<float> typed(sphere.view);
  const CellBox root = sphere.view.cells();
  for (SahCost formula : { SahCost::A, SahCost::B, SahCost::C })
  {
    KdTreeOptions options = sahOptions(0.0);
    options.sahCost = formula;
    const KdTree tree(sphere.view, options);
    const double surface = double(isokd::testing::bruteForceSurfaceCells(typed, root, 0.0));
    double best = INFINITY;
    int bestAxis = -1, bestPlane = -1;
    for (int axis = 0; axis < 3; ++axis)
    {
      for (int plane = 1; plane < root.hi[axis]; ++plane)
      {
        CellBox left = root;
        left.hi[axis] = plane;
        const double sl = double(isokd::testing::bruteForceSurfaceCells(typed, left, 0.0));
        const double cl = double(left.cellCount()), cr = double(root.cellCount()) - cl;
        const double cost = bruteForceCost(formula, sl, surface - sl, cl, cr);
        if (cost < best - 1e-12)
        {
          best = cost;
          bestAxis = axis;
          bestPlane = plane;
        }
      }
    }
    EXPECT_EQ(tree.nodes()[0].axis(), bestAxis) << "formula " << nameOf(formula);
    EXPECT_EQ(tree.nodes()[0].split(), bestPlane) << "formula " << nameOf(formula);
    isokd::testing::checkTreeInvariants(sphere.view, options);
  }
}

TEST(SahTree, InvariantsForEveryPolicyAndScalarType)
{
  const auto u8 = randomVolume<std::uint8_t>({ 19, 23, 14 }, 2);
  const auto f32 = randomVolume<float>({ 17, 12, 21 }, 4);
  const auto i16 = randomVolume<std::int16_t>({ 15, 15, 15 }, 6);
  for (SplitPolicy policy : { SplitPolicy::SurfaceAreaHeuristic, SplitPolicy::Hybrid })
  {
    for (int leaf : { 1, 4, 8 })
    {
      SCOPED_TRACE(std::string(nameOf(policy)) + " leaf " + std::to_string(leaf));
      isokd::testing::checkTreeInvariants(u8.view, sahOptions(200.0, policy, leaf));
      isokd::testing::checkTreeInvariants(f32.view, sahOptions(0.9, policy, leaf));
      isokd::testing::checkTreeInvariants(i16.view, sahOptions(20000.0, policy, leaf));
    }
  }
}

TEST(SahTree, SameTreeForAnyThreadCount)
{
  const FloatVolume ml = marschnerLobbVolume(80); // large enough for build tasks
  for (SplitPolicy policy : { SplitPolicy::Midpoint, SplitPolicy::SurfaceAreaHeuristic, SplitPolicy::Hybrid })
  {
    KdTreeOptions one = sahOptions(0.5, policy), two = one, three = one;
    one.threads = 1;
    two.threads = 2;
    three.threads = 3;
    const KdTree a(ml.view, one), b(ml.view, two), c(ml.view, three);
    ASSERT_EQ(a.nodes().size(), b.nodes().size());
    ASSERT_EQ(a.nodes().size(), c.nodes().size());
    EXPECT_EQ(std::memcmp(a.nodes().data(), b.nodes().data(), a.nodes().size() * sizeof(KdNode)), 0);
    EXPECT_EQ(std::memcmp(a.nodes().data(), c.nodes().data(), a.nodes().size() * sizeof(KdNode)), 0);
  }
}

TEST(SahTree, HybridSwitchesToMidpointBelowDenseNodes)
{
  const FloatVolume ml = marschnerLobbVolume(49);
  KdTreeOptions sah = sahOptions(0.5), allMidpoint = sahOptions(0.5, SplitPolicy::Hybrid), someMidpoint = allMidpoint;
  // Every node is "dense": below the root (whose SAH plane is the middle of the symmetric field
  // and, with 48 cells, a whole number of leaves) the hybrid tree is the midpoint tree.
  allMidpoint.hybridRatio = 0.0;
  const KdTree hybridAll(ml.view, allMidpoint), midpoint(ml.view, sahOptions(0.5, SplitPolicy::Midpoint));
  ASSERT_EQ(hybridAll.nodes().size(), midpoint.nodes().size());
  EXPECT_EQ(
    std::memcmp(hybridAll.nodes().data(), midpoint.nodes().data(), midpoint.nodes().size() * sizeof(KdNode)), 0);
  sah.hybridRatio = someMidpoint.hybridRatio = 1.0; // never dense: the hybrid tree is the SAH tree
  const KdTree hybridNone(ml.view, someMidpoint), pure(ml.view, sah);
  ASSERT_EQ(hybridNone.nodes().size(), pure.nodes().size());
  EXPECT_EQ(std::memcmp(hybridNone.nodes().data(), pure.nodes().data(), pure.nodes().size() * sizeof(KdNode)), 0);
}

/// Every tree kind gives the brute-force first hits, also for iso-values it was not built for.
void expectTreesMatchBruteForce(const VolumeView& view, double builtFor, const std::vector<std::vector<double>>& isos)
{
  for (SplitPolicy policy : { SplitPolicy::SurfaceAreaHeuristic, SplitPolicy::Hybrid })
  {
    const KdTree tree(view, sahOptions(builtFor, policy));
    const MacroCellGrid grid(view, 4);
    for (const std::vector<double>& iso : isos)
    {
      for (std::int64_t n = 0; n < 2000; ++n)
      {
        const IndexRay ray(randomRayThroughVolume(view, 31, n), view);
        const HitQuery brute({ Acceleration::None, nullptr, nullptr }, IntersectionMethod::Exact, iso);
        const HitQuery kd({ Acceleration::KdTree, nullptr, &tree }, IntersectionMethod::Exact, iso);
        TraversalCounters counters;
        dispatchScalarType(view.type,
          [&](auto tag)
          {
            const TypedVolume<decltype(tag)> typed(view);
            const Hit a = findFirstHit(typed, view.cells(), ray, brute, counters);
            const Hit b = findFirstHit(typed, view.cells(), ray, kd, counters);
            ASSERT_EQ(a.found, b.found) << nameOf(policy) << " ray " << n;
            if (a.found)
            {
              ASSERT_EQ(a.t, b.t) << nameOf(policy) << " ray " << n;
              ASSERT_EQ(a.isoIndex, b.isoIndex);
            }
          });
      }
    }
  }
}

TEST(SahTree, TraversalExactForOtherIsoValues)
{
  const FloatVolume ml = marschnerLobbVolume(41);
  expectTreesMatchBruteForce(ml.view, 0.5, { { 0.5 }, { 0.3 }, { 0.7, 0.2 } });
}

TEST(SahTree, DegenerateVolumes)
{
  // Constant volume (iso equal to the constant: every cell holds it), one non-empty cell,
  // the smallest volume, and a very thin slab.
  OwnedVolume<std::uint8_t> constant({ 12, 9, 7 });
  std::fill(constant.scalars.begin(), constant.scalars.end(), 50);
  isokd::testing::checkTreeInvariants(constant.view, sahOptions(50.0));
  isokd::testing::checkTreeInvariants(constant.view, sahOptions(51.0));

  OwnedVolume<float> single({ 16, 16, 16 });
  std::fill(single.scalars.begin(), single.scalars.end(), 0.0f);
  single.at(9, 4, 11) = 1.0f; // the 8 cells around this point hold iso 0.5
  const KdTree tree(single.view, sahOptions(0.5));
  isokd::testing::checkTreeInvariants(single.view, sahOptions(0.5));
  expectTreesMatchBruteForce(single.view, 0.5, { { 0.5 }, { 0.99 } });
  EXPECT_LT(tree.nodes().size(), 64u); // empty space is cut away in a few large leaves

  const auto tiny = randomVolume<std::int16_t>({ 2, 2, 2 }, 9);
  isokd::testing::checkTreeInvariants(tiny.view, sahOptions(0.0));

  const FloatVolume slab = sampleField({ 256, 256, 2 }, glm::dvec3(0.0), glm::dvec3(1.0),
    [](const glm::dvec3& p) { return std::sin(p.x * 0.05) * std::cos(p.y * 0.07) + 0.3 * p.z; });
  for (SplitPolicy policy : { SplitPolicy::SurfaceAreaHeuristic, SplitPolicy::Hybrid })
  {
    isokd::testing::checkTreeInvariants(slab.view, sahOptions(0.2, policy));
  }
  expectTreesMatchBruteForce(slab.view, 0.2, { { 0.2 }, { -0.4 } });
}

TEST(SahTree, BadOptions)
{
  const FloatVolume ml = marschnerLobbVolume(9);
  EXPECT_THROW(KdTree(ml.view, sahOptions(NAN)), InvalidInput);
  KdTreeOptions badRatio = sahOptions(0.5, SplitPolicy::Hybrid);
  badRatio.hybridRatio = 1.5;
  EXPECT_THROW(KdTree(ml.view, badRatio), InvalidInput);
}
} // namespace
