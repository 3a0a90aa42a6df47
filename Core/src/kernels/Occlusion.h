// Secondary rays from a hit on the exact surface: how much of a light reaches it (hard shadows)
// and how open its surroundings are (ambient occlusion), through the frame's accelerator, cell
// test, tie rule, clip planes and crop boxes, as primary rays are traced.
//
// An occlusion ray starts at the hit itself, in index space at the hit's cell + local point
// (what the primary ray's cell test found), not at a point pushed off the surface by an epsilon.
// In the cell the ray starts in, the field along it is the cubic A s^3 + B s^2 + C s + D of
// that cell with D = 0 for the hit's iso-value (the start lies on that surface): its other
// crossings there are the roots of A s^2 + B s + C in (0, 1], so exactly the root the ray
// starts from is left out and an occluder in the same cell, however close, is kept. The other
// iso-values' crossings in that cell, and everything behind it, are found by the ordinary
// traversal (from the cell's exit on).
#pragma once

#include "kernels/KernelIsa.h"

#include "isokd/RayCaster.h"
#include "kernels/Crossings.h"
#include "kernels/FirstHit.h"
#include "kernels/LeafCells.h"
#include "kernels/RayPlacement.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

namespace isokd::detail
{
inline namespace ISOKD_KERNEL_ISA
{

/// The roots of A s^2 + B s + C in (0, 1] (a line where A = 0), ascending; returns their count.
inline int quadraticRootsInUnit(double A, double B, double C, double roots[2])
{
  int count = 0;
  auto keep = [&](double s)
  {
    if (s > 0.0 && s <= 1.0)
    {
      roots[count++] = s;
    }
  };
  if (A == 0.0)
  {
    if (B != 0.0)
    {
      keep(-C / B);
    }
    return count;
  }
  const double discriminant = B * B - 4.0 * A * C;
  if (!(discriminant >= 0.0))
  {
    return 0;
  }
  // The stable pair of roots: q = -(B + sign(B) sqrt(disc)) / 2, roots q / A and C / q.
  const double q = -0.5 * (B + std::copysign(std::sqrt(discriminant), B));
  const double r0 = q / A, r1 = q != 0.0 ? C / q : r0;
  keep(std::min(r0, r1));
  if (r1 != r0)
  {
    keep(std::max(r0, r1));
  }
  return count;
}

/// A 64-bit mix of a pixel index (splitmix64's finaliser): the per-pixel rotation of the
/// ambient-occlusion directions, the same for any thread, tile or path.
inline std::uint64_t pixelHash(std::uint64_t x)
{
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

/// The van der Corput radical inverse of n in base 2 (the Hammersley set's second coordinate).
inline double radicalInverse(std::uint32_t n)
{
  n = (n << 16) | (n >> 16);
  n = ((n & 0x00ff00ffu) << 8) | ((n & 0xff00ff00u) >> 8);
  n = ((n & 0x0f0f0f0fu) << 4) | ((n & 0xf0f0f0f0u) >> 4);
  n = ((n & 0x33333333u) << 2) | ((n & 0xccccccccu) >> 2);
  n = ((n & 0x55555555u) << 1) | ((n & 0xaaaaaaaau) >> 1);
  return double(n) * 0x1p-32;
}

template<class T>
class OcclusionTracer
{
public:
  OcclusionTracer(const TypedVolume<T>& volume, const CellBox& cells, const HitQuery& query,
    const RayPlacement& placement, const RenderSettings& settings, const VolumeView& view)
    : volume_(volume)
    , cells_(cells)
    , query_(query)
    , ownMasks_(!query.blockMasks && query.acceleration == Acceleration::KdTree && query.tree
          ? std::make_unique<CellBlockMasks>(query.tree->rootBox())
          : nullptr)
    , traced_(query)
    , placement_(placement)
    , settings_(settings)
    , step_(view.spacing)
    , radius_(settings.shading.ambientOcclusionRadius > 0.0 ? settings.shading.ambientOcclusionRadius
                                                            : 0.1 * worldDiagonal(view, settings.scene))
  {
    if (ownMasks_)
    {
      traced_.blockMasks = ownMasks_.get();
    }
    // Per surface, the query of the others: what the start cell is searched for besides the
    // quadratic of the hit's own surface.
    for (int k = 0; k < query.isoCount; ++k)
    {
      std::vector<double> others;
      for (int j = 0; j < query.isoCount; ++j)
      {
        if (j != k)
        {
          others.push_back(query.isoValues[j]);
        }
      }
      othersOf_.emplace_back(Accelerator{ query.acceleration, query.grid, query.tree, nullptr }, query.method, others);
    }
  }

  /// How many lights cast shadows: the scene's, or the one headlight; numbered as shadeOf numbers them.
  int lightCount() const { return settings_.shading.lights.empty() ? 1 : int(settings_.shading.lights.size()); }

  /// What reaches `hit` along `worldRay` (the crossing at hit.t), whose unit world normal
  /// facing the viewer is `normal`: per light in `lights` (lightCount()) the fraction of its
  /// light, and the open fraction of the ambient-occlusion rays in `ambient`. `pixel` seeds the
  /// rotation of those rays.
  void visibilityAt(const Ray& worldRay, const Hit& hit, const glm::dvec3& normal, std::size_t pixel, double* lights,
    double& ambient, TraversalCounters& counters) const
  {
    const glm::dvec3 point = worldRay.origin + hit.t * worldRay.direction;
    const Shading& shading = settings_.shading;
    for (int l = 0; l < lightCount(); ++l)
    {
      lights[l] = 1.0;
      if (!shading.shadows)
      {
        continue;
      }
      glm::dvec3 towards = -worldRay.direction;
      double length = hit.t; // the headlight sits at the ray's origin
      if (!shading.lights.empty())
      {
        const Light& light = shading.lights[l];
        towards = light.direction;
        length = Infinity;
        if (light.positional)
        {
          const glm::dvec3 offset = light.position - point;
          length = glm::length(offset);
          towards = length > 0.0 ? offset / length : light.direction;
        }
      }
      if (glm::dot(normal, towards) > 0.0) // else the light adds nothing to this side anyway
      {
        lights[l] = transmittance(hit, point, towards, length, counters);
      }
    }
    ambient = shading.ambientOcclusionSamples > 0 ? openFraction(hit, point, normal, pixel, counters) : 1.0;
  }

  /// The fraction of light that travels from the hit at `point` (world) along the unit world
  /// direction `direction` over (0, length]: 1 when nothing is in between, the product of
  /// (1 - opacity) over the translucent crossings, 0 at an opaque one.
  double transmittance(const Hit& hit, const glm::dvec3& point, const glm::dvec3& direction, double length,
    TraversalCounters& counters) const
  {
    ++counters.occlusionRays;
    TraversalCounters own;
    Ray world;
    world.origin = point;
    world.direction = direction;
    world.tMin = 0.0;
    world.tMax = length;
    Ray placed;
    double through = 1.0;
    if (placement_.placeSecondary(world, placed))
    {
      IndexRay ray = placement_.indexRay(placed);
      ray.origin = glm::dvec3(hit.cell[0], hit.cell[1], hit.cell[2]) + hit.local; // the hit itself
      double onward = ray.tMin;
      if (ray.finite())
      {
        through = startCell(hit, placed, ray, onward, own);
        placed.tMin = onward;
        through = throughCrossings(
          cells_, traced_, placed, through, [](int surface) { return surface; }, own);
      }
    }
    counters.occlusionIntersectCalls += own.intersectCalls;
    return through;
  }

private:
  /// The world length of the volume's bounding-box diagonal (under its placement).
  static double worldDiagonal(const VolumeView& view, const SceneEmbedding& scene)
  {
    glm::dvec3 diagonal = view.boundsMax() - view.boundsMin();
    if (scene.worldToVolume)
    {
      diagonal = glm::dvec3(glm::inverse(*scene.worldToVolume) * glm::dvec4(diagonal, 0.0));
    }
    return glm::length(diagonal);
  }

  /// The transmittance of the crossings in the cell the ray starts in (the hit's cell, or its
  /// neighbour where the hit lies on a face the ray leaves through), and in `onward` the ray
  /// parameter where the ordinary traversal takes over (that cell's exit).
  double startCell(const Hit& hit, const Ray& placed, const IndexRay& ray, double& onward, TraversalCounters& own) const
  {
    CellIndex start = hit.cell;
    for (int a = 0; a < 3; ++a)
    {
      start[a] += hit.local[a] == 0.0 && ray.direction[a] < 0.0 ? -1 : 0;
      start[a] += hit.local[a] == 1.0 && ray.direction[a] > 0.0 ? 1 : 0;
      if (start[a] < cells_.lo[a] || start[a] >= cells_.hi[a])
      {
        onward = Infinity; // the ray leaves the volume where it starts
        return 1.0;
      }
    }
    double exit = ray.tMax;
    for (int a = 0; a < 3; ++a)
    {
      if (ray.direction[a] != 0.0)
      {
        exit = std::min(exit, ray.planeCrossing(a, start[a] + (ray.direction[a] > 0.0 ? 1 : 0)));
      }
    }
    onward = std::max(exit, ray.tMin);
    if (!(exit > 0.0))
    {
      return 1.0;
    }
    double corners[8];
    volume_.loadCorners(start[0], start[1], start[2], corners);
    const glm::dvec3 origin(start[0], start[1], start[2]);
    const glm::dvec3 a = ray.origin - origin, b = exit * ray.direction;
    double through = 1.0;
    // The hit's own surface: the cubic's other roots (D = 0 at the start).
    if (cornerRange(corners).finite)
    {
      ++own.intersectCalls;
      const CubicAlongRay f(corners, a, b, query_.isoValues[hit.isoIndex]);
      double roots[2];
      const int count = quadraticRootsInUnit(f.A, f.B, f.C, roots);
      for (int n = 0; n < count; ++n)
      {
        const double t = roots[n] * exit;
        if (t >= ray.tMin && t <= ray.tMax && placement_.visible(placed, t))
        {
          through *= 1.0 - settings_.surfaces[hit.isoIndex].opacity;
        }
      }
    }
    // The other surfaces in that cell, by the ordinary cell test, front to back.
    const HitQuery& others = othersOf_[hit.isoIndex];
    const CellBox cell{ start, { start[0] + 1, start[1] + 1, start[2] + 1 } };
    Ray inCell = placed;
    inCell.tMax = std::min(placed.tMax, exit);
    // `others` leaves out the hit's surface: its index k and those above shift down by one.
    return throughCrossings(
      cell, others, inCell, through, [&](int surface) { return surface < hit.isoIndex ? surface : surface + 1; }, own);
  }

  /// `through` times 1 - opacity for each crossing of the surfaces of `query` along `from` in
  /// `cells` (surface indices in settings as `surfaceOf` maps them), front to back, going on
  /// behind each one as translucent layers do (traceCrossings); 0 once one is opaque.
  template<class SurfaceOf>
  double throughCrossings(const CellBox& cells, const HitQuery& query, const Ray& from, double through,
    SurfaceOf&& surfaceOf, TraversalCounters& own) const
  {
    if (!(through > 0.0))
    {
      return through;
    }
    const auto trace = [&](const Ray& ray)
    {
      return placement_.firstHitBy(
        [&](const IndexRay& index) { return findFirstHitThroughMasks(volume_, cells, index, query, own); }, ray);
    };
    const auto goOn = [&](int, const Hit& crossing, double& tMin)
    {
      through *= 1.0 - settings_.surfaces[surfaceOf(crossing.isoIndex)].opacity;
      tMin = step_.onwardFrom(crossing.t);
      return through > 0.0;
    };
    Hit first;
    traceCrossings(0, from, trace, goOn, first);
    return through;
  }

  /// The mean transmittance of the ambient-occlusion rays of a hit: Hammersley points over the
  /// unit disk lifted to the hemisphere of `normal` (cosine-weighted, Malley's method), turned
  /// about the normal by the pixel's hash, each ray ambientOcclusionRadius long.
  double openFraction(const Hit& hit, const glm::dvec3& point, const glm::dvec3& normal, std::size_t pixel,
    TraversalCounters& counters) const
  {
    const int samples = settings_.shading.ambientOcclusionSamples;
    // An orthonormal basis around the normal (Duff et al. 2017).
    const double sign = std::copysign(1.0, normal.z);
    const double a = -1.0 / (sign + normal.z), b = normal.x * normal.y * a;
    const glm::dvec3 tangent(1.0 + sign * normal.x * normal.x * a, sign * b, -sign * normal.x);
    const glm::dvec3 bitangent(b, sign + normal.y * normal.y * a, -normal.y);
    const double turn = double(pixelHash(pixel) >> 11) * 0x1p-53;
    double open = 0.0;
    for (int n = 0; n < samples; ++n)
    {
      const double u = (n + 0.5) / samples, v = radicalInverse(std::uint32_t(n)) + turn;
      const double phi = 2.0 * 3.14159265358979323846 * (v - std::floor(v)), r = std::sqrt(u);
      const glm::dvec3 direction =
        glm::normalize(r * std::cos(phi) * tangent + r * std::sin(phi) * bitangent + std::sqrt(1.0 - u) * normal);
      open += transmittance(hit, point, direction, radius_, counters);
    }
    return open / samples;
  }

  const TypedVolume<T>& volume_;
  const CellBox& cells_;
  const HitQuery& query_;
  /// Without the frame's masks (single-ray frames), this tracer's own, filled as the rays meet
  /// blocks: a frame's occlusion rays take the same walk (and intersect calls) either way.
  const std::unique_ptr<CellBlockMasks> ownMasks_;
  HitQuery traced_; ///< the query the rays are traced with: query_ through cell masks
  const RayPlacement& placement_;
  const RenderSettings& settings_;
  const CrossingStep step_;
  const double radius_;
  std::vector<HitQuery> othersOf_;
};

} // namespace ISOKD_KERNEL_ISA
} // namespace isokd::detail
