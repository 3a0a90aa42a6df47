// Trees from stored nodes (checked before use), the scalar fingerprint that ties stored
// trees to their volume and the checksum that ties a stored tree's arrays to their build.
#include "isokd/KdTree.h"

#include <cstring>

namespace isokd
{

namespace
{
void checkStoredParts(const KdTree::Stored& stored, const CellBox& cells)
{
  if (stored.nodes.empty())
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
}

/// The offset to the right child of interior node n (whose box is `box`), checked: a link
/// into the far table, a split inside the box, both children stored, and each child's value
/// range inside the node's (its points are a subset; a tree whose levels were edited would
/// skip the nodes below a narrowed range).
std::size_t checkedRightOffset(const KdTree::Stored& stored, std::size_t n, const CellBox& box)
{
  const std::vector<KdNode>& nodes = stored.nodes;
  const KdNode& node = nodes[n];
  const int axis = node.axis(), split = node.split();
  const std::size_t offset = KdTree::rightOffset(node, stored.farOffsets.data(), stored.farOffsets.size());
  if (offset == 0 && node.link >= KdNode::FarLink)
  {
    throw InvalidInput("stored kD-tree is corrupt: node " + std::to_string(n) + " links past the far table");
  }
  if (split <= box.lo[axis] || split >= box.hi[axis] || n + offset >= nodes.size() || offset < 2)
  {
    throw InvalidInput("stored kD-tree is corrupt: node " + std::to_string(n) + " splits outside its box");
  }
  for (const std::size_t child : { n + 1, n + offset })
  {
    const KdNode& c = nodes[child];
    if (c.low <= c.high && (c.low < node.low || c.high > node.high))
    {
      throw InvalidInput(
        "stored kD-tree is corrupt: node " + std::to_string(child) + "'s value range is not inside its parent's");
    }
  }
  return offset;
}
} // namespace

KdTree KdTree::fromStored(Stored stored, const CellBox& cells)
{
  checkStoredParts(stored, cells);
  const std::vector<KdNode>& nodes = stored.nodes;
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
    const std::size_t offset = checkedRightOffset(stored, p.node, p.box);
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
  tree.statistics_.bytes =
    std::int64_t(nodes.size() * sizeof(KdNode) + stored.farOffsets.size() * sizeof(std::uint32_t));
  tree.nodes_ = std::move(stored.nodes);
  tree.farOffsets_ = std::move(stored.farOffsets);
  return tree;
}

namespace
{
/// FNV-1a over 64-bit words.
class Fnv
{
public:
  void mix(std::uint64_t word)
  {
    h_ ^= word;
    h_ *= 1099511628211ull;
  }
  /// 8-byte words of `bytes`, the tail bytes one by one.
  void mixBytes(const void* data, std::size_t size)
  {
    const auto* bytes = static_cast<const unsigned char*>(data);
    const std::size_t words = size / 8;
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
  }
  std::uint64_t value() const { return h_; }

private:
  std::uint64_t h_ = 1469598103934665603ull;
};

std::uint64_t bitsOf(double value)
{
  std::uint64_t bits;
  std::memcpy(&bits, &value, 8);
  return bits;
}
} // namespace

std::uint64_t scalarFingerprint(const VolumeView& volume)
{
  Fnv h;
  for (int a = 0; a < 3; ++a)
  {
    h.mix(std::uint64_t(volume.dimensions[a]));
  }
  h.mix(std::uint64_t(volume.type));
  h.mixBytes(volume.scalars, volume.byteSize());
  return h.value();
}

std::uint64_t storedTreeChecksum(const KdTree::Stored& stored, std::uint64_t scalars)
{
  Fnv h;
  h.mix(scalars);
  h.mix(stored.nodes.size());
  h.mixBytes(stored.nodes.data(), stored.nodes.size() * sizeof(KdNode));
  h.mix(stored.farOffsets.size());
  h.mixBytes(stored.farOffsets.data(), stored.farOffsets.size() * sizeof(std::uint32_t));
  h.mix(bitsOf(stored.levels.base()));
  h.mix(bitsOf(stored.levels.step()));
  h.mix(std::uint64_t(stored.leafSize));
  h.mix(std::uint64_t(stored.policy));
  return h.value();
}

} // namespace isokd
