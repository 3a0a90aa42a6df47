// The rays of a rectangle of pixels as one bundle, bounded by the four planes through the rays
// of its corner pixels: boxes tested against those planes before any ray of the rectangle is
// made (frustum culling), so that a rectangle whose rays reach no node holding an iso-value
// costs its four corner rays and a few node tests instead of a packet traversal per block.
//
// Why the planes hold every ray of the rectangle: a perspective camera's pixel rays share the
// eye and their directions are an affine function of the pixel (the image plane's pixel centres,
// or far-plane points of a projection whose w keeps its sign in front of the camera, which a
// projective map sends onto the convex quadrilateral of the corners' points), so each pixel's
// direction lies in the cone of the corner rays' directions; a parallel camera's rays share the
// direction and their origins form the parallelogram of the corners' origins. Index space is an
// affine image of world space, which keeps both. The test allows a margin of 1e-9 of the
// distance from the planes (far above the rounding of the rays and of the slab tests, ~1e-16 of
// it), so it never drops a box that a ray's own slab test would accept.
#pragma once

#include "kernels/KernelIsa.h"

#include "isokd/Ray.h"
#include "kernels/FirstHit.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace isokd
{
inline namespace ISOKD_KERNEL_ISA
{

class RayBundle
{
public:
  /// From the index-space rays of the rectangle's corner pixels, in order around it (lower
  /// left, lower right, upper right, upper left), which share their origin (perspective) or
  /// their direction (`parallel`).
  RayBundle(const IndexRay (&corners)[4], bool parallel)
  {
    glm::dvec3 centre(0.0), along(0.0);
    for (const IndexRay& corner : corners)
    {
      centre += 0.25 * corner.origin;
      along += 0.25 * corner.direction;
    }
    for (int k = 0; k < 4; ++k)
    {
      const IndexRay &from = corners[k], &to = corners[(k + 1) % 4];
      // The plane holding both corner rays; its normal towards the bundle's inside.
      glm::dvec3 normal =
        parallel ? glm::cross(to.origin - from.origin, along) : glm::cross(from.direction, to.direction);
      const double inside = parallel ? glm::dot(normal, centre - from.origin) : glm::dot(normal, along);
      normal = inside < 0.0 ? -normal : normal;
      normals_[k] = normal;
      points_[k] = from.origin;
    }
  }

  /// Whether some ray of the rectangle may meet `box`: false only when the box lies beyond one
  /// of the planes by more than the margin. A degenerate plane (a rectangle one pixel wide, a
  /// non-finite ray) culls nothing.
  bool mayMeet(const CellBox& box) const
  {
    for (int k = 0; k < 4; ++k)
    {
      const glm::dvec3& n = normals_[k];
      double reach = 0.0, scale = 0.0, size = 1.0;
      for (int a = 0; a < 3; ++a)
      {
        const double centre = 0.5 * (box.lo[a] + box.hi[a]) - points_[k][a], half = 0.5 * (box.hi[a] - box.lo[a]);
        reach += n[a] * centre + std::fabs(n[a]) * half; // the largest n . (p - point) over the box
        scale += std::fabs(n[a]);
        size = std::max(size, std::fabs(centre) + half);
      }
      if (reach < -1e-9 * scale * size)
      {
        return false;
      }
    }
    return true;
  }

private:
  glm::dvec3 normals_[4], points_[4];
};

/// Whether some ray of `bundle` may reach a leaf of the query's kD-tree that holds one of its
/// iso-values (never false when one does): the descent through the nodes holding one that the
/// bundle may meet, until the first such leaf. Each node test is counted as a ray-box test.
inline bool bundleMayHit(const HitQuery& query, const RayBundle& bundle, TraversalCounters& counters)
{
  const KdTree& tree = *query.tree;
  const KdNode* nodes = tree.nodes().data();
  struct Entry
  {
    CellBox box;
    std::uint32_t node;
  };
  detail::TraversalStack<Entry, 64> stack;
  Entry e{ tree.rootBox(), 0u };
  for (;;)
  {
    const KdNode& node = nodes[e.node];
    ++counters.rayBoxTests;
    if (node.holdsAny(query.levels.data(), query.isoCount) && bundle.mayMeet(e.box))
    {
      if (node.isLeaf())
      {
        return true;
      }
      const int axis = node.axis(), plane = node.split();
      Entry& high = stack.push();
      high.box = e.box;
      high.box.lo[axis] = plane;
      high.node = tree.rightChild(e.node);
      e.box.hi[axis] = plane;
      e.node = e.node + 1;
      continue;
    }
    if (stack.empty())
    {
      return false;
    }
    e = stack.pop();
  }
}

} // namespace ISOKD_KERNEL_ISA
} // namespace isokd
