// Min/max kD-tree over the cells of a volume (Wald et al., "Faster Isosurface Ray Tracing
// using Implicit KD-Trees", IEEE TVCG 2005). Every node stores the conservative min/max of
// the scalars below it, so one tree serves every iso-value: traversal descends only into
// children whose range holds an iso-value.
//
// Layout (after pbrt's kd-tree): 16-byte nodes in depth-first order, the left child right
// after its parent, the right child's index stored; the split is an integer cell boundary.
#pragma once

#include "isokd/Statistics.h"
#include "isokd/ValueInterval.h"
#include "isokd/Volume.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace isokd
{

struct KdNode
{
  ValueInterval range;
  std::uint32_t rightChild;   ///< 0 marks a leaf; the left child is always the next node
  std::uint32_t axisAndSplit; ///< split axis in the low 2 bits, split plane index above

  bool isLeaf() const { return rightChild == 0; }
  int axis() const { return int(axisAndSplit & 3u); }
  int split() const { return int(axisAndSplit >> 2); }
};
static_assert(sizeof(KdNode) == 16, "kD-tree nodes are 16 bytes");

/// How interior nodes choose their split plane.
enum class SplitPolicy
{
  Midpoint ///< centre of the node's largest extent (the implicit kD-tree of Wald et al.)
};

struct KdTreeOptions
{
  SplitPolicy policy = SplitPolicy::Midpoint;
  /// A node becomes a leaf once its largest extent is at most this many cells (the talk's 4 or 8).
  int leafSize = 4;
  int threads = 0;
  /// Called with the fraction done (0..1) from the calling thread; may be empty.
  std::function<void(double)> progress;
};

class KdTree
{
public:
  /// Deepest tree the fixed traversal stack supports.
  static constexpr int MaxDepth = 62;

  KdTree() = default;
  /// Builds the tree; throws InvalidInput on a bad volume or leafSize < 1.
  KdTree(const VolumeView& volume, const KdTreeOptions& options);

  const std::vector<KdNode>& nodes() const { return nodes_; }
  const CellBox& rootBox() const { return root_; }
  int leafSize() const { return leafSize_; }
  const BuildStatistics& statistics() const { return statistics_; }
  bool empty() const { return nodes_.empty(); }

  /// The child boxes of an interior node's box.
  static void splitBox(const CellBox& box, const KdNode& node, CellBox& left, CellBox& right)
  {
    left = right = box;
    left.hi[node.axis()] = node.split();
    right.lo[node.axis()] = node.split();
  }

private:
  std::vector<KdNode> nodes_;
  CellBox root_;
  int leafSize_ = 0;
  BuildStatistics statistics_;
};

} // namespace isokd
