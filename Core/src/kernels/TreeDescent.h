// The descent of the min/max kD-tree by packets (PacketTraversal.h): front to back through the
// nodes a packet's bounds may meet, and a leaf's blocks that hold marked cells, found once for
// the packets that reach it.
#pragma once

#include "kernels/KernelIsa.h"

#include "kernels/FirstHit.h"
#include "kernels/LeafCells.h"
#include "kernels/PacketBounds.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace isokd::detail
{
inline namespace ISOKD_KERNEL_ISA
{

/// The descent of the tree by packets with bounds `bounds`: front to back through the nodes
/// that hold an iso-value and that `bounds` may hit, `atLeaf(leaf, planes)` at each such leaf
/// (planes: the leaf as the packets meet it) until it returns true. Each node test is counted.
template<class AtLeaf>
void descendTree(const HitQuery& query, const PacketBounds& bounds, TraversalCounters& counters, AtLeaf&& atLeaf)
{
  struct Entry
  {
    CellBox box;
    PacketBox planes; ///< the box as the packet meets it
    std::uint32_t node;
  };
  const KdTree& tree = *query.tree;
  const KdNode* nodes = tree.nodes().data();
  TraversalStack<Entry, 64> stack;
  Entry e{ tree.rootBox(), bounds.boxOf(tree.rootBox()), 0u };
  for (;;)
  {
    const KdNode& node = nodes[e.node];
    ++counters.rayBoxTests;
    if (node.holdsAny(query.levels.data(), query.isoCount) && bounds.mayHit(e.planes))
    {
      if (!node.isLeaf())
      {
        // Near child first: the side of the shared origin (which lies on no split plane).
        const int axis = node.axis();
        const int plane = node.split();
        const double offset = plane - bounds.origin[axis];
        const bool lowFirst = bounds.origin[axis] < plane;
        Entry& far = stack.push();
        far.box = e.box;
        far.planes = e.planes;
        (lowFirst ? far.box.lo : far.box.hi)[axis] = plane;
        bounds.cut(far.planes, axis, lowFirst, offset);
        far.node = lowFirst ? tree.rightChild(e.node) : e.node + 1;
        (lowFirst ? e.box.hi : e.box.lo)[axis] = plane;
        bounds.cut(e.planes, axis, !lowFirst, offset);
        e.node = lowFirst ? e.node + 1 : tree.rightChild(e.node);
        continue;
      }
      if (atLeaf(e.box, e.planes))
      {
        return;
      }
    }
    if (stack.empty())
    {
      return;
    }
    e = stack.pop();
  }
}

/// A block of a leaf that holds marked cells of the leaf (CellBlockMasks): the block's first
/// cell, the mask of those cells and their box.
struct MarkedBlock
{
  CellIndex origin;
  std::uint64_t mask;
  CellBox marked;
};

/// The blocks of a leaf that hold its marked cells, in the order of the rays of one direction
/// octant, and the box of all those cells: found once for all the packets of a group that
/// reach the leaf. A packet that cannot meet that box meets none of the blocks' boxes inside it.
struct MarkedLeaf
{
  std::vector<MarkedBlock> blocks;
  CellBox box;

  /// The marked blocks of `leaf` for octant `octant` (bit a set: the rays go down axis a);
  /// false when it holds no marked cell.
  template<class T>
  bool find(const CellBox& leaf, int octant, CellBlockMasks& masks, const TypedVolume<T>& volume, const HitQuery& query)
  {
    blocks.clear();
    forEachBlock(leaf, octant,
      [&](const CellIndex& block, const CellBox& part)
      {
        const CellIndex origin{ BlockSide * block[0], BlockSide * block[1], BlockSide * block[2] };
        const std::uint64_t mask = masks.get(block[0], block[1], block[2], volume, query) & blockCells(origin, part);
        if (mask)
        {
          blocks.push_back(MarkedBlock{ origin, mask, markedBox(origin, mask) });
        }
        return false;
      });
    if (blocks.empty())
    {
      return false;
    }
    box = blocks[0].marked;
    for (const MarkedBlock& b : blocks)
    {
      for (int a = 0; a < 3; ++a)
      {
        box.lo[a] = std::min(box.lo[a], b.marked.lo[a]);
        box.hi[a] = std::max(box.hi[a], b.marked.hi[a]);
      }
    }
    return true;
  }
};

} // namespace ISOKD_KERNEL_ISA
} // namespace isokd::detail
