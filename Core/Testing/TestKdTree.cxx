// Invariants of the midpoint min/max kD-tree and the macro-cell grid, for every scalar type.
#include "TreeChecks.h"

#include "isokd/KdTree.h"
#include "isokd/MacroCellGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

namespace
{
using namespace isokd;
using isokd::testing::checkTreeInvariants;
using isokd::testing::OwnedVolume;
using isokd::testing::randomVolume;

template<class T>
class TreeInvariants : public ::testing::Test
{
};
TYPED_TEST_SUITE(TreeInvariants, isokd::testing::AllScalarTypes);

TYPED_TEST(TreeInvariants, RandomVolumeEveryLeafSize)
{
  const auto v = randomVolume<TypeParam>({ 23, 17, 12 }, 7);
  for (int leafSize : { 1, 2, 4, 8, 32 })
  {
    SCOPED_TRACE("leaf size " + std::to_string(leafSize));
    checkTreeInvariants(v.view, leafSize);
  }
}

TYPED_TEST(TreeInvariants, ThinAndMinimalVolumes)
{
  checkTreeInvariants(randomVolume<TypeParam>({ 2, 2, 2 }, 1).view, 4);
  checkTreeInvariants(randomVolume<TypeParam>({ 40, 33, 2 }, 2).view, 4);
  checkTreeInvariants(randomVolume<TypeParam>({ 2, 70, 3 }, 3).view, 1);
}

TYPED_TEST(TreeInvariants, GridBricksHoldTheirRange)
{
  const auto v = randomVolume<TypeParam>({ 19, 14, 9 }, 11);
  for (int size : { 1, 4, 7 })
  {
    const MacroCellGrid grid(v.view, size);
    for (int k = 0; k < grid.bricks()[2]; ++k)
      for (int j = 0; j < grid.bricks()[1]; ++j)
        for (int i = 0; i < grid.bricks()[0]; ++i)
        {
          CellBox box{ { i * size, j * size, k * size }, {} };
          for (int a = 0; a < 3; ++a)
          {
            box.hi[a] = std::min(box.lo[a] + size, v.view.cells().hi[a]);
          }
          const ValueInterval expected = isokd::testing::bruteForceRange(TypedVolume<TypeParam>(v.view), box);
          ASSERT_EQ(grid.range({ i, j, k }).min, expected.min);
          ASSERT_EQ(grid.range({ i, j, k }).max, expected.max);
        }
  }
}

TEST(KdTree, NonFiniteValuesAreLeftOutOfRanges)
{
  auto v = randomVolume<float>({ 9, 9, 9 }, 5);
  v.at(3, 3, 3) = NAN;
  v.at(8, 0, 0) = INFINITY;
  checkTreeInvariants(v.view, 2);
  // A leaf made only of NaN points gets an empty range that no iso-value enters.
  OwnedVolume<float> holes({ 3, 3, 3 });
  std::fill(holes.scalars.begin(), holes.scalars.end(), NAN);
  KdTreeOptions options;
  const KdTree tree(holes.view, options);
  const LevelQuery iso = tree.levels().query(0.0);
  EXPECT_GT(tree.nodes()[0].low, tree.nodes()[0].high);
  EXPECT_FALSE(tree.nodes()[0].holdsAny(&iso, 1));
}

TEST(KdTree, ConservativeRangesForLargeIntegers)
{
  // 16777217 = 2^24 + 1 has no float; the node range must still contain it.
  OwnedVolume<std::int32_t> v({ 2, 2, 2 });
  std::fill(v.scalars.begin(), v.scalars.end(), 16777217);
  const KdTree tree(v.view, KdTreeOptions{});
  const LevelQuery iso = tree.levels().query(16777217.0);
  EXPECT_TRUE(tree.nodes()[0].holdsAny(&iso, 1));
}

TEST(KdTree, FarLinksKeepTheTreeExact)
{
  checkTreeInvariants(randomVolume<std::uint8_t>({ 128, 128, 64 }, 11).view, 2);
}

TEST(KdTree, RefusesMorePointsPerAxisThanSplitsAddress)
{
  OwnedVolume<std::uint8_t> v({ KdNode::MaxPoints + 1, 2, 2 });
  EXPECT_THROW(KdTree(v.view, KdTreeOptions{}), InvalidInput);
}

TEST(KdTree, SameTreeForAnyThreadCount)
{
  const auto v = randomVolume<std::uint16_t>({ 64, 48, 40 }, 9);
  KdTreeOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const KdTree a(v.view, one), b(v.view, two);
  ASSERT_EQ(a.nodes().size(), b.nodes().size());
  for (std::size_t n = 0; n < a.nodes().size(); ++n)
  {
    ASSERT_EQ(std::memcmp(&a.nodes()[n], &b.nodes()[n], sizeof(KdNode)), 0) << "node " << n;
  }
}

TEST(KdTree, MemoryIsSmallAgainstTheVolume)
{
  const auto v = randomVolume<std::uint8_t>({ 128, 128, 64 }, 3);
  const KdTree tree(v.view, KdTreeOptions{});
  // 8-byte nodes, leaves of at most 4^3 cells: about a quarter of an 8-bit volume.
  EXPECT_LT(tree.statistics().bytes, std::int64_t(v.view.byteSize()) * 3 / 10);
}

TEST(KdTree, ReportsProgress)
{
  const auto v = randomVolume<std::uint8_t>({ 64, 64, 64 }, 3);
  KdTreeOptions options;
  double last = 0.0;
  int calls = 0;
  options.progress = [&](double f)
  {
    EXPECT_GE(f, last);
    last = f;
    ++calls;
  };
  const KdTree tree(v.view, options);
  EXPECT_GT(calls, 1);
  EXPECT_EQ(last, 1.0);
}
} // namespace
