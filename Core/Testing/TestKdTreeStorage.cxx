// Stored kD-trees (KdTree::Stored, KdTree::fromStored): round trips, far links, refused
// corruption, and the scalar fingerprint that pairs a stored tree with its data.
#include "TestVolumes.h"

#include "isokd/AnalyticFields.h"
#include "isokd/KdTree.h"

#include <gtest/gtest.h>

#include <cstring>

namespace
{
using namespace isokd;
TEST(KdTreeStorage, StoredNodesRoundTripAndCorruptionIsRefused)
{
  const FloatVolume ml = marschnerLobbVolume(33);
  for (SplitPolicy policy : { SplitPolicy::Midpoint, SplitPolicy::SurfaceAreaHeuristic })
  {
    KdTreeOptions options;
    options.policy = policy;
    options.isoValue = 0.5;
    options.leafSize = 4;
    const KdTree built(ml.view, options);
    const KdTree stored = KdTree::fromStored(built.stored(), ml.view.cells());
    EXPECT_EQ(std::memcmp(stored.nodes().data(), built.nodes().data(), built.nodes().size() * sizeof(KdNode)), 0);
    EXPECT_EQ(stored.statistics().maxDepth, built.statistics().maxDepth);
    EXPECT_EQ(stored.statistics().leaves, built.statistics().leaves);
    EXPECT_EQ(stored.levels().step(), built.levels().step());

    KdTree::Stored bad = built.stored();
    bad.nodes[0].axisAndSplit = std::uint16_t((bad.nodes[0].axisAndSplit & 3u) | (1000u << 2)); // outside the box
    EXPECT_THROW(KdTree::fromStored(bad, ml.view.cells()), InvalidInput);
    bad = built.stored();
    bad.nodes[0].link = std::uint16_t(bad.nodes.size()); // right child past the end
    EXPECT_THROW(KdTree::fromStored(bad, ml.view.cells()), InvalidInput);
    bad = built.stored();
    bad.nodes[0].link = KdNode::FarLink; // a far link without a far table
    EXPECT_THROW(KdTree::fromStored(bad, ml.view.cells()), InvalidInput);
    bad = built.stored();
    bad.nodes.push_back(bad.nodes.back()); // a node no parent reaches
    EXPECT_THROW(KdTree::fromStored(bad, ml.view.cells()), InvalidInput);
    bad = built.stored();
    bad.levels = ValueLevels(0.0, 0.0);
    EXPECT_THROW(KdTree::fromStored(bad, ml.view.cells()), InvalidInput);
    bad = built.stored();
    bad.nodes.clear();
    EXPECT_THROW(KdTree::fromStored(bad, ml.view.cells()), InvalidInput);
  }
}

TEST(KdTreeStorage, FarLinksRoundTrip)
{
  // 2-cell leaves over ~10^6 cells: the top subtrees exceed 2^15 nodes, so their right
  // children go through the far table.
  const auto v = isokd::testing::randomVolume<std::uint8_t>({ 128, 128, 64 }, 11);
  KdTreeOptions options;
  options.leafSize = 2;
  const KdTree built(v.view, options);
  ASSERT_FALSE(built.farOffsets().empty());
  const KdTree stored = KdTree::fromStored(built.stored(), v.view.cells());
  EXPECT_EQ(stored.farOffsets(), built.farOffsets());
  KdTree::Stored bad = built.stored();
  bad.farOffsets[0] += 1; // the right child moves off the depth-first order
  EXPECT_THROW(KdTree::fromStored(bad, v.view.cells()), InvalidInput);
}

TEST(KdTreeStorage, ChildRangesOutsideTheParentsAreRefused)
{
  // A root whose max was set to 0 once gave a blank image: every child range leaves it.
  const FloatVolume ml = marschnerLobbVolume(17);
  const KdTree built(ml.view, KdTreeOptions{});
  KdTree::Stored bad = built.stored();
  bad.nodes[0].high = 0;
  EXPECT_THROW(KdTree::fromStored(bad, ml.view.cells()), InvalidInput);
  bad = built.stored();
  bad.nodes[1].low = std::uint16_t(bad.nodes[0].low - 1); // a child wider than its parent
  ASSERT_LT(bad.nodes[0].low, 65535);
  if (bad.nodes[0].low > 0)
  {
    EXPECT_THROW(KdTree::fromStored(bad, ml.view.cells()), InvalidInput);
  }
  // A narrowed interior node leaves its children outside; a narrowed leaf stays inside its
  // parent: structurally valid, refused only by the checksum of the stored arrays.
  bad = built.stored();
  bad.nodes[1].high = bad.nodes[1].low;
  ASSERT_FALSE(bad.nodes[1].isLeaf());
  EXPECT_THROW(KdTree::fromStored(bad, ml.view.cells()), InvalidInput);
  bad = built.stored();
  std::size_t leaf = 0;
  while (!bad.nodes[leaf].isLeaf())
  {
    ++leaf;
  }
  bad.nodes[leaf].high = bad.nodes[leaf].low;
  EXPECT_NO_THROW(KdTree::fromStored(bad, ml.view.cells()));
}

TEST(KdTreeStorage, ChecksumChangesWithEveryPartOfTheTree)
{
  const FloatVolume ml = marschnerLobbVolume(17);
  const KdTree built(ml.view, KdTreeOptions{});
  const std::uint64_t scalars = scalarFingerprint(ml.view), genuine = storedTreeChecksum(built.stored(), scalars);
  EXPECT_EQ(genuine, storedTreeChecksum(built.stored(), scalars));
  EXPECT_NE(genuine, storedTreeChecksum(built.stored(), scalars + 1));
  KdTree::Stored edited = built.stored();
  edited.nodes[1].high = std::uint16_t(edited.nodes[1].high - 1);
  EXPECT_NE(genuine, storedTreeChecksum(edited, scalars));
  edited = built.stored();
  edited.levels = ValueLevels(edited.levels.base(), 2.0 * edited.levels.step());
  EXPECT_NE(genuine, storedTreeChecksum(edited, scalars));
  edited = built.stored();
  edited.leafSize += 1;
  EXPECT_NE(genuine, storedTreeChecksum(edited, scalars));
  edited = built.stored();
  edited.farOffsets.push_back(0);
  EXPECT_NE(genuine, storedTreeChecksum(edited, scalars));
}

TEST(KdTreeStorage, FingerprintChangesWithAnyScalar)
{
  FloatVolume ml = marschnerLobbVolume(9);
  const std::uint64_t before = scalarFingerprint(ml.view);
  EXPECT_EQ(before, scalarFingerprint(ml.view));
  ml.scalars[700] += 1e-3f;
  EXPECT_NE(before, scalarFingerprint(ml.view));
}
} // namespace
