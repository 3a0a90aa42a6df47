// Brute-force checks of kD-tree invariants, shared by the Core tests (synthetic volumes) and
// the real-data tests: every node's range equals a scan of its points, every cell lies in
// exactly one leaf, leaves obey the size threshold, and the statistics describe the tree.
#pragma once

#include "TestVolumes.h"

#include "isokd/KdTree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace isokd::testing
{

/// Brute-force range of the finite values on the points of a cell box (cells lo..hi-1 touch
/// points lo..hi), rounded to float the way nodes store it.
template<class T>
ValueInterval bruteForceRange(const TypedVolume<T>& v, const CellBox& box)
{
  double lo = INFINITY, hi = -INFINITY;
  for (int k = box.lo[2]; k <= box.hi[2]; ++k)
    for (int j = box.lo[1]; j <= box.hi[1]; ++j)
      for (int i = box.lo[0]; i <= box.hi[0]; ++i)
      {
        const double x = v.value(i, j, k);
        if (std::isfinite(x))
        {
          lo = std::fmin(lo, x);
          hi = std::fmax(hi, x);
        }
      }
  return conservativeInterval(lo, hi);
}

/// Cells of `box` whose finite corner range holds `iso`, counted one by one.
template<class T>
std::int64_t bruteForceSurfaceCells(const TypedVolume<T>& v, const CellBox& box, double iso)
{
  std::int64_t count = 0;
  for (int k = box.lo[2]; k < box.hi[2]; ++k)
    for (int j = box.lo[1]; j < box.hi[1]; ++j)
      for (int i = box.lo[0]; i < box.hi[0]; ++i)
      {
        double c[8];
        v.loadCorners(i, j, k, c);
        const CornerRange r = cornerRange(c);
        count += r.finite && r.min <= iso && iso <= r.max;
      }
  return count;
}

/// Builds the tree of `options` and checks it; midpoint trees must also split the largest
/// extent, and only SAH/hybrid leaves without surface cells may exceed the leaf size.
template<class T>
void checkTreeInvariants(const VolumeView& view, const TypedVolume<T>& v, const KdTreeOptions& options)
{
  const int leafSize = options.leafSize;
  const bool midpoint = options.policy == SplitPolicy::Midpoint;
  const KdTree tree(view, options);
  const CellBox cells = view.cells();
  std::vector<int> owner(std::size_t(cells.cellCount()), 0);
  std::int64_t leaves = 0;
  int maxDepth = 0;
  std::function<void(std::uint32_t, const CellBox&, int)> visit = [&](std::uint32_t n, const CellBox& box, int depth)
  {
    const KdNode& node = tree.nodes().at(n);
    maxDepth = std::max(maxDepth, depth);
    const ValueInterval expected = bruteForceRange(v, box);
    if (expected.empty())
    {
      ASSERT_GT(node.low, node.high) << "node " << n << " holds no finite value";
    }
    else
    {
      ASSERT_EQ(node.low, tree.levels().floorLevel(expected.min)) << "node " << n;
      ASSERT_EQ(node.high, tree.levels().ceilLevel(expected.max)) << "node " << n;
    }
    if (node.isLeaf())
    {
      ++leaves;
      if (box.extent(box.largestAxis()) > leafSize)
      {
        ASSERT_FALSE(midpoint) << "leaf " << n << " exceeds the threshold";
        ASSERT_TRUE(depth == KdTree::MaxDepth || bruteForceSurfaceCells(v, box, options.isoValue) == 0)
          << "SAH leaf " << n << " exceeds the threshold but holds surface cells";
      }
      for (int k = box.lo[2]; k < box.hi[2]; ++k)
        for (int j = box.lo[1]; j < box.hi[1]; ++j)
          for (int i = box.lo[0]; i < box.hi[0]; ++i)
          {
            ++owner[i + std::size_t(cells.hi[0]) * (j + std::size_t(cells.hi[1]) * k)];
          }
      return;
    }
    ASSERT_GT(box.extent(box.largestAxis()), leafSize) << "interior node " << n << " is small enough to be a leaf";
    if (midpoint)
    {
      ASSERT_EQ(node.axis(), box.largestAxis());
      // The middle in whole leaves: half the leaves a row needs (the last may be narrower).
      const int leaves = (box.extent(node.axis()) + leafSize - 1) / leafSize;
      ASSERT_EQ(node.split(), box.lo[node.axis()] + leafSize * (leaves / 2));
    }
    ASSERT_GT(node.split(), box.lo[node.axis()]);
    ASSERT_LT(node.split(), box.hi[node.axis()]);
    CellBox left, right;
    KdTree::splitBox(box, node, left, right);
    visit(n + 1, left, depth + 1);
    visit(tree.rightChild(n), right, depth + 1);
  };
  visit(0, cells, 0);
  for (std::size_t c = 0; c < owner.size(); ++c)
  {
    ASSERT_EQ(owner[c], 1) << "cell " << c << " lies in " << owner[c] << " leaves";
  }
  EXPECT_EQ(tree.statistics().nodes, std::int64_t(tree.nodes().size()));
  EXPECT_EQ(tree.statistics().leaves, leaves);
  EXPECT_EQ(tree.statistics().maxDepth, maxDepth);
  EXPECT_EQ(tree.statistics().bytes,
    std::int64_t(tree.nodes().size() * sizeof(KdNode) + tree.farOffsets().size() * sizeof(std::uint32_t)));
  if constexpr (std::is_integral_v<T> && sizeof(T) <= 2)
  {
    EXPECT_EQ(tree.levels().step(), 1.0) << "8/16-bit data: the levels are the values themselves";
  }
  EXPECT_EQ(2 * leaves - 1, tree.statistics().nodes); // a full binary tree
}

/// The same for any scalar type, dispatched at run time.
inline void checkTreeInvariants(const VolumeView& view, const KdTreeOptions& options)
{
  dispatchScalarType(
    view.type, [&](auto tag) { checkTreeInvariants(view, TypedVolume<decltype(tag)>(view), options); });
}

/// The midpoint tree with `leafSize`.
inline void checkTreeInvariants(const VolumeView& view, int leafSize)
{
  KdTreeOptions options;
  options.leafSize = leafSize;
  checkTreeInvariants(view, options);
}

} // namespace isokd::testing
