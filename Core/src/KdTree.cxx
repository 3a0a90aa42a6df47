// Construction of the min/max kD-trees: one recursive builder for the three split policies.
//   1. Decide the node: leaf (small enough, no surface cells for SAH, or too deep) or split
//      (midpoint, or the least-cost SAH plane found with the summed-area table).
//   2. Recurse; large subtrees become OpenMP tasks that build into their own node arrays,
//      concatenated in depth-first order afterwards (child offsets are relative, so nothing
//      is patched). The tree depends only on the data: identical for any thread count.
//   3. Leaves scan their points for the min/max; interior ranges merge their children's.
//   4. Pack the wide build nodes into 8-byte nodes: ranges as 16-bit levels of the root's
//      range, right-child offsets of 2^15 and more through the far-offset table.
#include "isokd/KdTree.h"

#include "kernels/LeafCells.h"

#include "isokd/Threads.h"
#include "kernels/SummedAreaTable.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <type_traits>

namespace isokd
{

namespace
{
/// Subtrees with more cells than this are built as separate OpenMP tasks.
constexpr std::int64_t TaskCells = 1 << 15;

/// A node while building: float range and 32-bit offset, packed into a KdNode at the end.
struct BuildNode
{
  ValueInterval range;
  std::uint32_t rightOffset; ///< 0 marks a leaf
  std::uint32_t axis, split;
};

struct Split
{
  int axis = -1; ///< -1: make a leaf
  int plane = 0;
};

template<class T>
class TreeBuilder
{
public:
  TreeBuilder(const VolumeView& volume, const KdTreeOptions& options, const SummedAreaTable* table)
    : volume_(volume)
    , options_(options)
    , table_(table)
    , totalCells_(double(volume.cells().cellCount()))
  {
  }

  /// Appends the subtree of `box` to `out` in depth-first order; returns its depth below `depth`.
  int build(std::vector<BuildNode>& out, const CellBox& box, int depth, bool midpointOnly)
  {
    const std::size_t index = out.size();
    out.push_back(BuildNode{ {}, 0u, 0u, 0u });
    const Split split = chooseSplit(box, depth, midpointOnly);
    if (split.axis < 0)
    {
      out[index].range = pointRange(volume_, box);
      leaves_.fetch_add(1, std::memory_order_relaxed);
      reportProgress(box.cellCount());
      return depth;
    }
    CellBox left = box, right = box;
    left.hi[split.axis] = split.plane;
    right.lo[split.axis] = split.plane;
    // Hybrid: once a node is dense in surface cells, its whole subtree splits at midpoints.
    const bool childrenMidpoint = midpointOnly || switchesToMidpoint(box);
    int leftDepth, rightDepth;
    std::size_t rightIndex;
    if (box.cellCount() > TaskCells)
    {
      std::vector<BuildNode> leftNodes, rightNodes;
#pragma omp task shared(leftNodes, leftDepth, left)
      leftDepth = build(leftNodes, left, depth + 1, childrenMidpoint);
#pragma omp task shared(rightNodes, rightDepth, right)
      rightDepth = build(rightNodes, right, depth + 1, childrenMidpoint);
#pragma omp taskwait
      rightIndex = index + 1 + leftNodes.size();
      out.insert(out.end(), leftNodes.begin(), leftNodes.end());
      out.insert(out.end(), rightNodes.begin(), rightNodes.end());
    }
    else
    {
      leftDepth = build(out, left, depth + 1, childrenMidpoint);
      rightIndex = out.size();
      rightDepth = build(out, right, depth + 1, childrenMidpoint);
    }
    BuildNode& node = out[index];
    node.range = merge(out[index + 1].range, out[rightIndex].range);
    node.rightOffset = std::uint32_t(rightIndex - index);
    node.axis = std::uint32_t(split.axis);
    node.split = std::uint32_t(split.plane);
    return std::max(leftDepth, rightDepth);
  }

  std::int64_t leaves() const
  {
    return leaves_.load();
  }

private:
  Split chooseSplit(const CellBox& box, int depth, bool midpointOnly) const
  {
    const int largest = box.largestAxis();
    if (box.extent(largest) <= options_.leafSize || depth >= KdTree::MaxDepth)
    {
      return {};
    }
    // The middle in whole leaves: every leaf but the last of a row is leafSize wide, as in the
    // implicit kD-tree's power-of-two grid (odd extents would otherwise leave 2-3-cell leaves).
    const int leaves = (box.extent(largest) + options_.leafSize - 1) / options_.leafSize;
    const Split midpoint{ largest, box.lo[largest] + options_.leafSize * (leaves / 2) };
    if (options_.policy == SplitPolicy::Midpoint || midpointOnly)
    {
      return midpoint;
    }
    // Schilling (2009)'s three cases: no surface cells -> leaf; only surface cells -> midpoint;
    // otherwise the least-cost plane over all axes.
    const std::int64_t surface = table_->count(box), cells = box.cellCount();
    if (surface == 0)
    {
      return {};
    }
    if (surface == cells)
    {
      return midpoint;
    }
    return bestPlane(box, double(surface), double(cells));
  }

  bool switchesToMidpoint(const CellBox& box) const
  {
    if (options_.policy != SplitPolicy::Hybrid)
    {
      return false;
    }
    return double(table_->count(box)) >= options_.hybridRatio * double(box.cellCount());
  }

  /// Every cell boundary inside the box on every axis; ties keep the first (lowest axis, plane).
  Split bestPlane(const CellBox& box, double surface, double cells) const
  {
    Split best;
    double bestCost = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis)
    {
      const double slab = cells / box.extent(axis); // cells per unit of this axis
      CellBox left = box;
      for (int plane = box.lo[axis] + 1; plane < box.hi[axis]; ++plane)
      {
        left.hi[axis] = plane;
        const double surfaceLeft = double(table_->count(left)), surfaceRight = surface - surfaceLeft;
        const double cellsLeft = slab * (plane - box.lo[axis]), cellsRight = cells - cellsLeft;
        double cost = 0.0;
        switch (options_.sahCost)
        {
          case SahCost::A:
            cost = -(surfaceLeft * surfaceLeft / cellsLeft + surfaceRight * surfaceRight / cellsRight) / surface;
            break;
          case SahCost::B:
            cost = -(surfaceLeft / cellsLeft + surfaceRight / cellsRight) / cells;
            break;
          case SahCost::C:
            cost = (surfaceLeft * cellsLeft + surfaceRight * cellsRight) / (cells * surface);
            break;
        }
        if (cost < bestCost)
        {
          bestCost = cost;
          best = { axis, plane };
        }
      }
    }
    return best;
  }

  /// Any thread may finish a leaf; one at a time reports, and never a smaller fraction.
  void reportProgress(std::int64_t cells)
  {
    const std::int64_t done = cellsDone_.fetch_add(cells, std::memory_order_relaxed) + cells;
    if (options_.progress && progressLock_.try_lock())
    {
      if (done > reported_)
      {
        reported_ = done;
        options_.progress(double(done) / totalCells_);
      }
      progressLock_.unlock();
    }
  }

  TypedVolume<T> volume_;
  const KdTreeOptions& options_;
  const SummedAreaTable* table_;
  double totalCells_;
  std::atomic<std::int64_t> leaves_{ 0 };
  std::atomic<std::int64_t> cellsDone_{ 0 };
  std::mutex progressLock_;
  std::int64_t reported_ = 0;
};
/// Step 4: the 8-byte nodes and the far-offset table of the wide build nodes.
void packNodes(const std::vector<BuildNode>& wide, const ValueLevels& levels, int threads, std::vector<KdNode>& nodes,
  std::vector<std::uint32_t>& farOffsets)
{
  const std::int64_t count = std::int64_t(wide.size());
  nodes.resize(wide.size());
  // Ranges and splits: independent per node.
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::int64_t n = 0; n < count; ++n)
  {
    const BuildNode& w = wide[std::size_t(n)];
    KdNode& node = nodes[std::size_t(n)];
    if (w.range.empty())
    {
      node.low = ValueLevels::MaxLevel; // holds no iso-value
      node.high = 0;
    }
    else
    {
      node.low = levels.floorLevel(w.range.min);
      node.high = levels.ceilLevel(w.range.max);
    }
    node.axisAndSplit = w.rightOffset == 0 ? std::uint16_t(3u) : std::uint16_t(w.axis | (w.split << 2));
  }
  // Links in depth-first order, so the far table is too.
  for (std::size_t n = 0; n < wide.size(); ++n)
  {
    const std::uint32_t offset = wide[n].rightOffset; // 0 for leaves
    if (offset < KdNode::FarLink)
    {
      nodes[n].link = std::uint16_t(offset);
      continue;
    }
    if (farOffsets.size() >= std::size_t(0x10000 - KdNode::FarLink))
    {
      throw InvalidInput("the volume needs more kD-tree nodes than the 8-byte node layout addresses; use a larger "
                         "leaf size");
    }
    nodes[n].link = std::uint16_t(KdNode::FarLink + farOffsets.size());
    farOffsets.push_back(offset);
  }
}
} // namespace

namespace
{
/// The next tree's id: every tree built or read from storage gets its own.
std::uint64_t nextTreeId()
{
  static std::atomic<std::uint64_t> next{ 1 };
  return next++;
}
} // namespace

KdTree::KdTree()
  : id_(nextTreeId())
{
}

KdTree::KdTree(const VolumeView& volume, const KdTreeOptions& options)
  : root_(volume.cells())
  , leafSize_(options.leafSize)
  , policy_(options.policy)
  , id_(nextTreeId())
{
  volume.validate();
  if (options.leafSize < 1)
  {
    throw InvalidInput("kD-tree leaf size must be at least 1 cell, got " + std::to_string(options.leafSize));
  }
  for (int a = 0; a < 3; ++a)
  {
    if (volume.dimensions[a] > KdNode::MaxPoints)
    {
      throw InvalidInput("the kD-tree supports at most " + std::to_string(KdNode::MaxPoints) +
        " points per axis, got " + std::to_string(volume.dimensions[a]));
    }
  }
  const bool usesTable = options.policy != SplitPolicy::Midpoint;
  if (usesTable && !std::isfinite(options.isoValue))
  {
    throw InvalidInput("the SAH and hybrid kD-trees need a finite iso-value to build for");
  }
  if (options.policy == SplitPolicy::Hybrid && !(options.hybridRatio >= 0.0 && options.hybridRatio <= 1.0))
  {
    throw InvalidInput("the hybrid ratio must lie in [0, 1], got " + std::to_string(options.hybridRatio));
  }
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<SummedAreaTable> table;
  if (usesTable)
  {
    table = std::make_unique<SummedAreaTable>(volume, options.isoValue, options.threads);
    statistics_.satBytes = table->bytes();
    statistics_.satSeconds = table->seconds();
  }
  std::vector<BuildNode> wide;
  dispatchScalarType(volume.type,
    [&](auto tag)
    {
      using T = decltype(tag);
      TreeBuilder<T> builder(volume, options, table.get());
#pragma omp parallel num_threads(resolveThreads(options.threads))
#pragma omp single
      statistics_.maxDepth = builder.build(wide, root_, 0, false);
      statistics_.leaves = builder.leaves();
      levels_ = ValueLevels::forRange(wide[0].range, std::is_integral_v<T>);
    });
  packNodes(wide, levels_, resolveThreads(options.threads), nodes_, farOffsets_);
  if (options.progress)
  {
    options.progress(1.0);
  }
  statistics_.nodes = std::int64_t(nodes_.size());
  statistics_.bytes = std::int64_t(nodes_.size() * sizeof(KdNode) + farOffsets_.size() * sizeof(std::uint32_t));
  statistics_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace isokd
