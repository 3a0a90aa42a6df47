// The types that Core's public headers share: how cells are tested and which structure finds
// them, what a ray's first hit is.
#pragma once

#include "isokd/EnumNames.h"
#include "isokd/Ray.h"
#include "isokd/Volume.h"

#include <glm/vec3.hpp>

namespace isokd
{

/// The values are vtkIsoRayCastMapper's constants (checked there).
enum class IntersectionMethod
{
  Exact,    ///< Marmitt: cubic along the ray, split at its extrema, first sign change refined
  Neubauer, ///< repeated linear interpolation (3 steps) between entry and exit
  Linear,   ///< one linear interpolation between entry and exit values
  Midpoint  ///< hit at the segment midpoint when the corner range holds the iso-value
};

template<>
struct EnumTable<IntersectionMethod>
{
  static constexpr const char* kind = "intersection method";
  static constexpr EnumEntry<IntersectionMethod> entries[] = { { IntersectionMethod::Exact, "exact", "Exact" },
    { IntersectionMethod::Neubauer, "neubauer", "Neubauer" }, { IntersectionMethod::Linear, "linear", "Linear" },
    { IntersectionMethod::Midpoint, "midpoint", "Midpoint" } };
};

/// The values are vtkIsoRayCastMapper's constants (checked there).
enum class Acceleration
{
  None,        ///< brute force: walk every cell the ray passes
  UniformGrid, ///< macro-cell min/max grid
  KdTree       ///< min/max kD-tree
};

template<>
struct EnumTable<Acceleration>
{
  static constexpr const char* kind = "acceleration";
  static constexpr EnumEntry<Acceleration> entries[] = { { Acceleration::KdTree, "kdtree", "kD-Tree" },
    { Acceleration::UniformGrid, "grid", "Uniform Grid" }, { Acceleration::None, "none", "None" } };
};

/// The instruction sets Core's frame kernel is built for, narrowest first: one kernel per set,
/// the same images, depths, hits and counters from each (RenderSettings::instructionSet).
enum class InstructionSet
{
  Sse2,  ///< two doubles a lane group: any x86-64 (elsewhere the portable build of the same kernel)
  Avx2,  ///< four (x86-64 with AVX2)
  Avx512 ///< eight (x86-64 with AVX-512 F, DQ, BW and VL)
};

template<>
struct EnumTable<InstructionSet>
{
  static constexpr const char* kind = "instruction set";
  static constexpr EnumEntry<InstructionSet> entries[] = { { InstructionSet::Sse2, "sse2", "SSE2" },
    { InstructionSet::Avx2, "avx2", "AVX2" }, { InstructionSet::Avx512, "avx512", "AVX-512" } };
};

/// The widest instruction set this CPU runs that Core has a kernel for.
InstructionSet widestInstructionSet();

class MacroCellGrid;
class KdTree;
class CellMaskCache;

/// The acceleration structure a render traverses (grid or tree as named by `acceleration`).
struct Accelerator
{
  Acceleration acceleration = Acceleration::None;
  const MacroCellGrid* grid = nullptr;
  const KdTree* tree = nullptr;
  /// Optional, for a kD-tree: where the frames keep the cell masks of the tree's iso-values
  /// between them (CellMaskCache.h). Without it every frame computes the masks it meets anew.
  CellMaskCache* cellMasks = nullptr;
};

struct Hit
{
  bool found = false;
  double t = Infinity; ///< ray parameter (world distance for a unit direction)
  int isoIndex = -1;   ///< which iso-value was hit
  CellIndex cell{ 0, 0, 0 };
  glm::dvec3 local{ 0.0 }; ///< hit point in the cell's unit coordinates
};

/// The grid point nearest a hit: the corner of its cell on the hit's side of each axis's
/// midpoint (the lower one at exactly 0.5).
inline CellIndex nearestGridPoint(const Hit& hit)
{
  return { hit.cell[0] + (hit.local.x > 0.5 ? 1 : 0), hit.cell[1] + (hit.local.y > 0.5 ? 1 : 0),
    hit.cell[2] + (hit.local.z > 0.5 ? 1 : 0) };
}

} // namespace isokd
