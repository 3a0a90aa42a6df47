// Trees from stored nodes (checked before use) and the scalar fingerprint that ties stored
// trees to their volume.
#include "isokd/KdTree.h"

#include <cstring>

namespace isokd
{

KdTree KdTree::fromStored(Stored stored, const CellBox& cells)
{
  const std::vector<KdNode>& nodes = stored.nodes;
  const std::vector<std::uint32_t>& far = stored.farOffsets;
  if (nodes.empty())
  {
    throw InvalidInput("stored kD-tree has no nodes");
  }
  if (!stored.levels.valid())
  {
    throw InvalidInput("stored kD-tree has invalid value levels");
  }
  for (int a = 0; a < 3; ++a)
  {
    if (cells.hi[a] >= KdNode::MaxPoints)
    {
      throw InvalidInput("stored kD-tree is for a volume larger than the node layout supports");
    }
  }
  // Walk the tree depth first; the node reached next must always be the next one stored.
  struct Pending
  {
    std::size_t node;
    CellBox box;
    int depth;
  };
  std::vector<Pending> stack{ { 0, cells, 0 } };
  std::size_t expected = 0;
  std::int64_t leaves = 0;
  int maxDepth = 0;
  while (!stack.empty())
  {
    const Pending p = stack.back();
    stack.pop_back();
    if (p.node != expected || p.node >= nodes.size())
    {
      throw InvalidInput("stored kD-tree is corrupt: node " + std::to_string(p.node) + " out of depth-first order");
    }
    ++expected;
    maxDepth = std::max(maxDepth, p.depth);
    if (p.depth > MaxDepth)
    {
      throw InvalidInput("stored kD-tree is deeper than " + std::to_string(MaxDepth) + " levels");
    }
    const KdNode& node = nodes[p.node];
    if (node.isLeaf())
    {
      ++leaves;
      continue;
    }
    const int axis = node.axis(), split = node.split();
    const std::size_t offset = rightOffset(node, far.data(), far.size());
    if (offset == 0 && node.link >= KdNode::FarLink)
    {
      throw InvalidInput("stored kD-tree is corrupt: node " + std::to_string(p.node) + " links past the far table");
    }
    if (split <= p.box.lo[axis] || split >= p.box.hi[axis] || p.node + offset >= nodes.size() || offset < 2)
    {
      throw InvalidInput("stored kD-tree is corrupt: node " + std::to_string(p.node) + " splits outside its box");
    }
    CellBox left, right;
    splitBox(p.box, node, left, right);
    stack.push_back({ p.node + offset, right, p.depth + 1 });
    stack.push_back({ p.node + 1, left, p.depth + 1 });
  }
  if (expected != nodes.size())
  {
    throw InvalidInput("stored kD-tree is corrupt: " + std::to_string(nodes.size() - expected) + " unused nodes");
  }
  KdTree tree;
  tree.root_ = cells;
  tree.leafSize_ = stored.leafSize;
  tree.policy_ = stored.policy;
  tree.levels_ = stored.levels;
  tree.statistics_.nodes = std::int64_t(nodes.size());
  tree.statistics_.leaves = leaves;
  tree.statistics_.maxDepth = maxDepth;
  tree.statistics_.bytes = std::int64_t(nodes.size() * sizeof(KdNode) + far.size() * sizeof(std::uint32_t));
  tree.nodes_ = std::move(stored.nodes);
  tree.farOffsets_ = std::move(stored.farOffsets);
  return tree;
}

std::uint64_t scalarFingerprint(const VolumeView& volume)
{
  // FNV-1a over the header, then over 8-byte words of the scalars (tail bytes one by one).
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t word)
  {
    h ^= word;
    h *= 1099511628211ull;
  };
  for (int a = 0; a < 3; ++a)
  {
    mix(std::uint64_t(volume.dimensions[a]));
  }
  mix(std::uint64_t(volume.type));
  const auto* bytes = static_cast<const unsigned char*>(volume.scalars);
  const std::size_t size = volume.byteSize(), words = size / 8;
  for (std::size_t w = 0; w < words; ++w)
  {
    std::uint64_t word;
    std::memcpy(&word, bytes + 8 * w, 8);
    mix(word);
  }
  for (std::size_t b = 8 * words; b < size; ++b)
  {
    mix(bytes[b]);
  }
  return h;
}

} // namespace isokd
