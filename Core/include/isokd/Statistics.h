// The counters of Schilling (2009)'s evaluation: per render (intersect calls, ray-box tests,
// volume accesses) and per acceleration-structure build (nodes, depth, memory, time).
#pragma once

#include <cstdint>

namespace isokd
{

/// Work done while tracing rays. Integer sums, so totals are identical for any thread count.
struct TraversalCounters
{
  std::int64_t intersectCalls = 0; ///< cell intersection tests (method invocations)
  std::int64_t rayBoxTests = 0;    ///< kD-tree nodes or macro-cells whose box the ray was tested against
  std::int64_t volumeAccesses = 0; ///< voxel reads (8 per visited cell)
  std::int64_t cellsVisited = 0;   ///< cells the DDA walked
  /// Shadow and ambient-occlusion rays (Shading::shadows, ambientOcclusionSamples) and their
  /// cell intersection tests; the counters above count primary rays only.
  std::int64_t occlusionRays = 0;
  std::int64_t occlusionIntersectCalls = 0;

  TraversalCounters& operator+=(const TraversalCounters& o)
  {
    intersectCalls += o.intersectCalls;
    rayBoxTests += o.rayBoxTests;
    volumeAccesses += o.volumeAccesses;
    cellsVisited += o.cellsVisited;
    occlusionRays += o.occlusionRays;
    occlusionIntersectCalls += o.occlusionIntersectCalls;
    return *this;
  }
};

struct BuildStatistics
{
  std::int64_t nodes = 0; ///< tree nodes, or macro-cells of a grid
  std::int64_t leaves = 0;
  int maxDepth = 0;
  std::int64_t bytes = 0;    ///< memory of the structure
  double seconds = 0.0;      ///< wall-clock build time (summed-area table included)
  std::int64_t satBytes = 0; ///< summed-area table memory (SAH and hybrid trees; freed after the build)
  double satSeconds = 0.0;   ///< summed-area table build time
};

struct RenderStatistics
{
  TraversalCounters counters;
  /// the kernel that traced the frame (an InstructionSet of Types.h: sse2, avx2, avx512)
  const char* kernel = "";
  std::int64_t rays = 0;
  std::int64_t hits = 0;
  double seconds = 0.0;
};

} // namespace isokd
