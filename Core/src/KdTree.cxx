// Midpoint min/max kD-tree build in three steps:
//   1. lay out the node structure depth first (cheap integer arithmetic, sequential),
//   2. scan each leaf's voxels for its min/max (the expensive part, parallel over leaves),
//   3. propagate ranges bottom-up (children follow parents, so one reverse sweep).
// The result is independent of the thread count.
#include "isokd/KdTree.h"

#include "isokd/Threads.h"

#include <algorithm>
#include <chrono>

namespace isokd
{

namespace
{
struct PendingLeaf
{
  std::uint32_t node;
  CellBox box;
};

class StructureBuilder
{
public:
  StructureBuilder(std::vector<KdNode>& nodes, std::vector<PendingLeaf>& leaves, int leafSize)
    : nodes_(nodes)
    , leaves_(leaves)
    , leafSize_(leafSize)
  {
  }

  int build(const CellBox& box, int depth)
  {
    const std::uint32_t index = std::uint32_t(nodes_.size());
    nodes_.push_back(KdNode{ {}, 0u, 0u });
    const int axis = box.largestAxis();
    if (box.extent(axis) <= leafSize_)
    {
      leaves_.push_back({ index, box });
      return depth;
    }
    // Midpoint split of the largest extent (Wald et al. 2005).
    const int split = box.lo[axis] + box.extent(axis) / 2;
    CellBox left = box, right = box;
    left.hi[axis] = split;
    right.lo[axis] = split;
    const int leftDepth = build(left, depth + 1);
    nodes_[index].rightChild = std::uint32_t(nodes_.size());
    nodes_[index].axisAndSplit = std::uint32_t(axis) | (std::uint32_t(split) << 2);
    return std::max(leftDepth, build(right, depth + 1));
  }

private:
  std::vector<KdNode>& nodes_;
  std::vector<PendingLeaf>& leaves_;
  int leafSize_;
};
} // namespace

KdTree::KdTree(const VolumeView& volume, const KdTreeOptions& options)
  : root_(volume.cells())
  , leafSize_(options.leafSize)
{
  volume.validate();
  if (options.leafSize < 1)
  {
    throw InvalidInput("kD-tree leaf size must be at least 1 cell, got " + std::to_string(options.leafSize));
  }
  const auto start = std::chrono::steady_clock::now();

  // Step 1: structure.
  std::vector<PendingLeaf> leaves;
  StructureBuilder builder(nodes_, leaves, options.leafSize);
  statistics_.maxDepth = builder.build(root_, 0);
  if (statistics_.maxDepth > MaxDepth)
  {
    throw InvalidInput("kD-tree would be deeper than " + std::to_string(MaxDepth) + " levels");
  }

  // Step 2: leaf ranges, in parallel; progress from the calling thread.
  const std::int64_t leafCount = std::int64_t(leaves.size());
  dispatchScalarType(volume.type,
    [&](auto tag)
    {
      const TypedVolume<decltype(tag)> typed(volume);
      const std::int64_t chunk = std::max<std::int64_t>(1, leafCount / 64);
      for (std::int64_t first = 0; first < leafCount; first += chunk)
      {
        const std::int64_t last = std::min(leafCount, first + chunk);
#pragma omp parallel for schedule(dynamic, 64) num_threads(resolveThreads(options.threads))
        for (std::int64_t n = first; n < last; ++n)
        {
          nodes_[leaves[n].node].range = pointRange(typed, leaves[n].box);
        }
        if (options.progress)
        {
          options.progress(double(last) / double(leafCount));
        }
      }
    });

  // Step 3: bottom-up ranges; children have larger indices than their parent.
  for (std::size_t n = nodes_.size(); n-- > 0;)
  {
    KdNode& node = nodes_[n];
    if (!node.isLeaf())
    {
      node.range = merge(nodes_[n + 1].range, nodes_[node.rightChild].range);
    }
  }

  statistics_.nodes = std::int64_t(nodes_.size());
  statistics_.leaves = leafCount;
  statistics_.bytes = std::int64_t(nodes_.size() * sizeof(KdNode));
  statistics_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace isokd
