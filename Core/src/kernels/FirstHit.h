// First hit of a ray with the iso-surface(s): the cell test shared by every accelerator, and
// the three ways to find the cells to test (brute-force DDA, uniform macro-cell grid,
// front-to-back min/max kD-tree traversal). All three report bit-identical hits.
#pragma once

#include "kernels/KernelIsa.h"

#include "isokd/KdTree.h"
#include "isokd/MacroCellGrid.h"
#include "isokd/Statistics.h"
#include "kernels/CellIntersection.h"
#include "kernels/CellWalk.h"

#include <memory>
#include <new>
#include <type_traits>
#include <vector>

namespace isokd
{
class CellBlockMasks;

inline namespace ISOKD_KERNEL_ISA
{

/// What a traversal needs besides the ray, built once per frame and shared by all its rays:
/// the structure, the method, the iso-values sought and, for a kD-tree, their node levels.
struct HitQuery
{
  HitQuery(const Accelerator& structure, IntersectionMethod cellMethod, std::vector<double> values)
    : acceleration(structure.acceleration)
    , grid(structure.grid)
    , tree(structure.tree)
    , method(cellMethod)
    , isoValues(std::move(values))
    , isoCount(int(isoValues.size()))
  {
    if (acceleration == Acceleration::KdTree && tree)
    {
      for (const double iso : isoValues)
      {
        levels.push_back(tree->levels().query(iso)); // a node's range test: two integer compares
      }
    }
  }

  Acceleration acceleration;
  const MacroCellGrid* grid;
  const KdTree* tree;
  IntersectionMethod method;
  std::vector<double> isoValues;
  int isoCount;
  std::vector<LevelQuery> levels; ///< the iso-values in the tree's 16-bit node levels
  /// Optional cell masks of the volume's blocks for these iso-values (packet traversal only;
  /// owned by the frame or its CellMaskCache). They fill lazily, thread-safe, as rays meet blocks.
  CellBlockMasks* blockMasks = nullptr;
};

} // namespace ISOKD_KERNEL_ISA
namespace detail
{
inline namespace ISOKD_KERNEL_ISA
{
/// Tests one cell for all iso-values; used as the visitor of walkCells. `Screened`: the cells
/// come from a block cell mask (LeafCells.h), which already holds the cell test's rejection
/// (finite corners whose range holds an iso-value), so it is not repeated.
template<class T, bool Screened = false>
struct CellTester
{
  const TypedVolume<T>& volume;
  const IndexRay& ray;
  const HitQuery& query;
  TraversalCounters& counters;
  Hit& hit;

  bool operator()(const CellIndex& c, double tIn, double tOut) const
  {
    ++counters.cellsVisited;
    counters.volumeAccesses += 8;
    double corners[8];
    if constexpr (Screened)
    {
      volume.loadCorners(c[0], c[1], c[2], corners);
    }
    else if constexpr (std::is_integral_v<T>)
    {
      // Most visited cells cannot hold the surface: reject them on the raw integers first,
      // converting to double only the corners of cells that pass.
      const T* p = volume.data + volume.index(c[0], c[1], c[2]);
      const std::int64_t y = volume.strideY, z = volume.strideZ;
      const T v[8] = { p[0], p[1], p[y], p[y + 1], p[z], p[z + 1], p[z + y], p[z + y + 1] };
      T lo = v[0], hi = v[0];
      for (int n = 1; n < 8; ++n)
      {
        lo = v[n] < lo ? v[n] : lo;
        hi = v[n] > hi ? v[n] : hi;
      }
      bool holds = false;
      for (int n = 0; n < query.isoCount; ++n)
      {
        holds = holds || (double(lo) <= query.isoValues[n] && query.isoValues[n] <= double(hi));
      }
      if (!holds)
      {
        return false;
      }
      for (int n = 0; n < 8; ++n)
      {
        corners[n] = double(v[n]); // the corner order of TypedVolume::loadCorners
      }
    }
    else
    {
      volume.loadCorners(c[0], c[1], c[2], corners);
    }
    return test(c, corners, tIn, tOut);
  }

  /// The crossing at s (in [0, 1]) that the exact method found for the one iso-value in the
  /// screened cell c, along the ray's part [tIn, tOut] in it clipped to the ray's interval
  /// (PacketCells.h; the cell's visit is counted there): recorded as the cell test records it.
  void visitSolved(const CellIndex& c, double tIn, double tOut, double s) const
  {
    static_assert(Screened, "only a screened cell of one iso-value holds it for certain");
    tIn = tIn > ray.tMin ? tIn : ray.tMin;
    tOut = tOut < ray.tMax ? tOut : ray.tMax;
    const glm::dvec3 cellOrigin(c[0], c[1], c[2]);
    const glm::dvec3 a = ray.at(tIn) - cellOrigin;
    const glm::dvec3 b = ray.at(tOut) - cellOrigin - a;
    record(c, tIn, tOut, a, b, s, 0);
  }

private:
  /// The cell test on the loaded corners of cell c, for the ray's part [tIn, tOut] in it.
  bool test(const CellIndex& c, const double corners[8], double tIn, double tOut) const
  {
    tIn = tIn > ray.tMin ? tIn : ray.tMin;
    tOut = tOut < ray.tMax ? tOut : ray.tMax;
    if (tIn > tOut)
    {
      return false;
    }
    // A screened cell of one iso-value holds it; otherwise the range picks the iso-values.
    const bool allHeld = Screened && query.isoCount == 1;
    const CornerRange range = allHeld ? CornerRange{ -Infinity, Infinity, true } : cornerRange(corners);
    if (!range.finite)
    {
      return false; // a NaN or infinite corner makes the cell a hole in the data
    }
    const glm::dvec3 cellOrigin(c[0], c[1], c[2]);
    const glm::dvec3 a = ray.at(tIn) - cellOrigin;
    const glm::dvec3 b = ray.at(tOut) - cellOrigin - a;
    double bestS = Infinity;
    int bestIso = -1;
    for (int n = 0; n < query.isoCount; ++n)
    {
      const double iso = query.isoValues[n];
      if (iso < range.min || iso > range.max)
      {
        continue;
      }
      ++counters.intersectCalls;
      const double s = intersectCell(query.method, corners, a, b, iso);
      if (s >= 0.0 && s < bestS)
      {
        bestS = s;
        bestIso = n;
      }
    }
    return bestIso >= 0 && record(c, tIn, tOut, a, b, bestS, bestIso);
  }

  /// The hit at s in cell c on [tIn, tOut] (clipped), entering at a with chord b; true.
  bool record(
    const CellIndex& c, double tIn, double tOut, const glm::dvec3& a, const glm::dvec3& b, double s, int isoIndex) const
  {
    hit.found = true;
    hit.t = tIn + s * (tOut - tIn);
    hit.isoIndex = isoIndex;
    hit.cell = c;
    hit.local = a + s * b;
    return true;
  }
};

/// A traversal stack on the call frame that spills to the heap beyond `Local` entries (a frame
/// sized for KdTree::MaxDepth would cost stack probes on every ray; deeper pushes, rare even in
/// deep SAH trees, go to the heap).
template<class Entry, int Local>
class TraversalStack
{
public:
  bool empty() const { return size_ == 0; }
  /// The new top entry, to be filled in.
  Entry& push()
  {
    ++size_;
    return size_ <= Local ? *::new (&local_[size_ - 1].entry) Entry : spill_.emplace_back();
  }
  Entry pop()
  {
    --size_;
    if (size_ < Local)
    {
      return local_[size_].entry;
    }
    Entry e = spill_.back();
    spill_.pop_back();
    return e;
  }

private:
  static_assert(std::is_trivially_destructible_v<Entry>, "entries are left behind, not destroyed");
  /// Room for an entry, constructed only when pushed (a stack is made for every traversal).
  union Slot
  {
    Slot() {}
    Entry entry;
  };
  Slot local_[Local];
  std::vector<Entry> spill_;
  int size_ = 0;
};

template<class T>
bool firstHitGrid(const CellTester<T>& test, const IndexRay& ray, const CellBox& cells, const MacroCellGrid& grid,
  double t0, double t1, TraversalCounters& counters, const HitQuery& query)
{
  const int size = grid.brickSize();
  const CellBox bricks{ { 0, 0, 0 }, grid.bricks() };
  return walkCells(
    ray, bricks, t0, t1,
    [&](const CellIndex& brick, double tIn, double tOut)
    {
      ++counters.rayBoxTests;
      if (!grid.range(brick).containsAny(query.isoValues.data(), query.isoCount))
      {
        return false;
      }
      CellBox box;
      for (int a = 0; a < 3; ++a)
      {
        box.lo[a] = brick[a] * size;
        box.hi[a] = std::min(box.lo[a] + size, cells.hi[a]);
      }
      return walkCells(ray, box, tIn > t0 ? tIn : t0, tOut < t1 ? tOut : t1, test);
    },
    size);
}

/// The first hit along `ray` over [t0, t1] through the kD-tree's nodes holding an iso-value,
/// each leaf reached (its box and the ray's interval in it) walked by `walkLeaf(box, tNear,
/// tFar)`, true at a hit.
template<class WalkLeaf>
bool firstHitKdTree(const IndexRay& ray, const KdTree& tree, double t0, double t1, TraversalCounters& counters,
  const HitQuery& query, WalkLeaf&& walkLeaf)
{
  // Front-to-back traversal with an explicit stack (pbrt's kd-tree traversal). The current node's
  // box is narrowed in place at each split; only a deferred far child copies it.
  struct Entry
  {
    CellBox box;
    double tNear, tFar;
    std::uint32_t node;
  };
  TraversalStack<Entry, 48> stack;
  Entry e{ tree.rootBox(), t0, t1, 0u };
  const KdNode* nodes = tree.nodes().data();
  for (;;)
  {
    const KdNode& node = nodes[e.node];
    ++counters.rayBoxTests;
    if (node.holdsAny(query.levels.data(), query.isoCount))
    {
      if (node.isLeaf())
      {
        if (walkLeaf(e.box, e.tNear, e.tFar))
        {
          return true;
        }
      }
      else
      {
        // Interior node: order the children along the ray and clip the interval at the plane.
        const int axis = node.axis();
        const int plane = node.split();
        const double o = ray.origin[axis];
        const bool lowFirst = o < plane || (o == plane && ray.direction[axis] <= 0.0);
        const std::uint32_t right = tree.rightChild(e.node);
        const std::uint32_t nearNode = lowFirst ? e.node + 1 : right;
        const std::uint32_t farNode = lowFirst ? right : e.node + 1;
        const double tPlane = ray.planeCrossing(axis, plane);
        if (tPlane > e.tFar || tPlane <= 0.0 || ray.direction[axis] == 0.0)
        {
          (lowFirst ? e.box.hi : e.box.lo)[axis] = plane; // only the near side is crossed
          e.node = nearNode;
        }
        else if (tPlane < e.tNear)
        {
          (lowFirst ? e.box.lo : e.box.hi)[axis] = plane; // only the far side is crossed
          e.node = farNode;
        }
        else
        {
          __builtin_prefetch(&nodes[farNode]); // visited later: start the (likely) cache miss now
          Entry& far = stack.push();
          far.box = e.box;
          (lowFirst ? far.box.lo : far.box.hi)[axis] = plane;
          far.tNear = tPlane;
          far.tFar = e.tFar;
          far.node = farNode;
          (lowFirst ? e.box.hi : e.box.lo)[axis] = plane;
          e.tFar = tPlane;
          e.node = nearNode;
        }
        continue;
      }
    }
    if (stack.empty())
    {
      return false;
    }
    e = stack.pop();
  }
}
} // namespace ISOKD_KERNEL_ISA
} // namespace detail
inline namespace ISOKD_KERNEL_ISA
{

/// Finds the first hit along `ray` (index space) through `volume`.
template<class T>
Hit findFirstHit(const TypedVolume<T>& volume, const CellBox& cells, const IndexRay& ray, const HitQuery& query,
  TraversalCounters& counters)
{
  Hit hit;
  double t0 = ray.tMin, t1 = ray.tMax;
  if (query.isoCount <= 0 || !ray.finite() || !clipToCellBox(ray, cells, t0, t1))
  {
    return hit;
  }
  const detail::CellTester<T> test{ volume, ray, query, counters, hit };
  switch (query.acceleration)
  {
    case Acceleration::None:
      walkCells(ray, cells, t0, t1, test);
      break;
    case Acceleration::UniformGrid:
      detail::firstHitGrid(test, ray, cells, *query.grid, t0, t1, counters, query);
      break;
    case Acceleration::KdTree:
      detail::firstHitKdTree(ray, *query.tree, t0, t1, counters, query,
        [&](const CellBox& leaf, double tNear, double tFar) { return walkCells(ray, leaf, tNear, tFar, test); });
      break;
  }
  return hit;
}

} // namespace ISOKD_KERNEL_ISA
} // namespace isokd
