// Front-to-back enumeration of the cells (or macro-cells of edge `cellSize`) that a ray
// passes inside a box of cells: the 3-D DDA of Amanatides & Woo. Brute force, the uniform
// grid and the kD-tree leaves all walk cells with this one function.
//
// The walker reports each cell with its exact entry/exit parameters computed from the cell's
// own planes, never accumulated along the walk, so a cell gets bit-identical [tIn, tOut]
// whichever accelerator reached it: first hits agree exactly between accelerators.
#pragma once

#include "kernels/KernelIsa.h"

#include "isokd/Ray.h"

#include <cmath>

namespace isokd
{
inline namespace ISOKD_KERNEL_ISA
{

/// Calls `visit(cell, tIn, tOut)` for each cell of `box` (in units of `cellSize` cells, so
/// cell m spans [m*cellSize, (m+1)*cellSize)) that the ray meets between tStart and tEnd,
/// front to back, until `visit` returns true. Returns whether a visit returned true.
/// Bounded by construction: each step moves one cell along an axis the ray advances on, so
/// the walk ends after at most the sum of the box's extents, whatever the ray's values are.
template<class Visit>
inline bool walkCells(
  const IndexRay& ray, const CellBox& box, double tStart, double tEnd, Visit&& visit, int cellSize = 1)
{
  const double scale = double(cellSize);
  const glm::dvec3 start = ray.at(tStart);
  CellIndex cell;
  int step[3];
  double tNext[3], tEnter[3];
  for (int a = 0; a < 3; ++a)
  {
    // Clamped as a double: converting a far-away (or NaN) coordinate to int first is undefined.
    const double c = std::floor(start[a] / scale);
    cell[a] = c >= box.lo[a] ? (c < box.hi[a] ? int(c) : box.hi[a] - 1) : box.lo[a];
    step[a] = ray.direction[a] > 0.0 ? 1 : (ray.direction[a] < 0.0 ? -1 : 0);
  }
  auto planes = [&](int a)
  {
    if (step[a] == 0)
    {
      tEnter[a] = -Infinity;
      tNext[a] = Infinity;
      return;
    }
    const double near = (cell[a] + (step[a] < 0 ? 1 : 0)) * scale;
    const double far = (cell[a] + (step[a] > 0 ? 1 : 0)) * scale;
    tEnter[a] = (near - ray.origin[a]) * ray.inverseDirection[a];
    tNext[a] = (far - ray.origin[a]) * ray.inverseDirection[a];
  };
  planes(0);
  planes(1);
  planes(2);
  const int maxSteps = box.extent(0) + box.extent(1) + box.extent(2);
  for (int steps = 0; steps <= maxSteps; ++steps)
  {
    const double tIn01 = tEnter[0] > tEnter[1] ? tEnter[0] : tEnter[1];
    const double tIn = tIn01 > tEnter[2] ? tIn01 : tEnter[2];
    const int axis = tNext[0] < tNext[1] ? (tNext[0] < tNext[2] ? 0 : 2) : (tNext[1] < tNext[2] ? 1 : 2);
    const double tOut = tNext[axis];
    // Cells the ray only touches along an edge or at a corner (tOut == tIn) are skipped: no
    // surface is crossed there, and which of the touching cells a DDA steps through is a
    // matter of tie-breaking (the masked leaf walk of LeafCells.h skips them as well).
    if (tOut > tIn && visit(cell, tIn, tOut))
    {
      return true;
    }
    if (!(tOut <= tEnd) || step[axis] == 0)
    {
      return false; // past the end, or a ray that advances on no axis (NaN or zero direction)
    }
    cell[axis] += step[axis];
    if (cell[axis] < box.lo[axis] || cell[axis] >= box.hi[axis])
    {
      return false;
    }
    // The new cell's entry plane on this axis is the old cell's exit plane: same value.
    tEnter[axis] = tNext[axis];
    tNext[axis] = ((cell[axis] + (step[axis] > 0 ? 1 : 0)) * scale - ray.origin[axis]) * ray.inverseDirection[axis];
  }
  return false;
}

} // namespace ISOKD_KERNEL_ISA
} // namespace isokd
