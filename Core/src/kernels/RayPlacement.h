// Where a frame's rays run through the volume: a pixel's world ray shortened by the opaque
// geometry already drawn and by the clip planes, mapped into volume coordinates by the volume's
// placement, then in index space; with crop boxes, only its parts inside them.
#pragma once

#include "isokd/RayCaster.h"
#include "kernels/FirstHit.h"

#include <utility>
#include <vector>

namespace isokd::detail
{

class RayPlacement
{
public:
  RayPlacement(const VolumeView& volume, const SceneEmbedding& scene);

  /// Whether the scene changes the rays at all (opaque depth, clip planes, placement, crop
  /// boxes); when not, a world ray is traced as it is.
  bool changesRays() const { return changesRays_; }
  bool cropped() const { return !cropCells_.empty(); }

  /// The ray of `pixel` in volume coordinates, limited by opaque geometry and clipping planes;
  /// false when nothing of it is left.
  bool place(const Ray& world, std::size_t pixel, Ray& out) const;
  /// A secondary ray (from a hit towards a light, or an ambient-occlusion ray) in volume
  /// coordinates: limited by the clipping planes as place() limits a pixel's ray (opaque
  /// geometry is known per pixel only, for primary rays); false when nothing of it is left.
  bool placeSecondary(const Ray& world, Ray& out) const;
  /// Whether the point at t of a placed ray lies in the crop boxes (always, without them).
  bool visible(const Ray& placed, double t) const
  {
    if (cropCells_.empty())
    {
      return true;
    }
    const glm::dvec3 p = (placed.origin + t * placed.direction - origin_) * inverseSpacing_;
    for (const auto& crop : cropCells_)
    {
      if (p.x >= crop.first.x && p.y >= crop.first.y && p.z >= crop.first.z && p.x <= crop.second.x &&
        p.y <= crop.second.y && p.z <= crop.second.z)
      {
        return true;
      }
    }
    return false;
  }
  /// A world ray mapped by the placement alone, as place() maps it.
  Ray placedOnly(Ray ray) const
  {
    if (scene_.worldToVolume)
    {
      mapByPlacement(ray);
    }
    return ray;
  }
  /// A ray in volume coordinates as the traversals take it (index space).
  IndexRay indexRay(const Ray& placed) const { return IndexRay(placed, origin_, inverseSpacing_); }
  const glm::dvec3& origin() const { return origin_; }
  const glm::dvec3& inverseSpacing() const { return inverseSpacing_; }

  /// The first hit along a placed ray from its tMin on: in the visible crop boxes, or the whole
  /// volume.
  template<class T>
  Hit firstHit(const TypedVolume<T>& volume, const CellBox& cells, const HitQuery& query, const Ray& placed,
    TraversalCounters& counters) const
  {
    return firstHitBy([&](const IndexRay& ray) { return findFirstHit(volume, cells, ray, query, counters); }, placed);
  }

  /// firstHit with the first hit along an index ray found by `find(ray)`.
  template<class Find>
  Hit firstHitBy(Find&& find, const Ray& placed) const
  {
    if (cropCells_.empty())
    {
      return find(indexRay(placed));
    }
    Hit nearest;
    for (const auto& crop : cropCells_)
    {
      IndexRay ray = indexRay(placed);
      if (clipToBox(ray, crop.first, crop.second, ray.tMin, ray.tMax))
      {
        const Hit candidate = find(ray);
        if (candidate.found && candidate.t < nearest.t)
        {
          nearest = candidate;
        }
      }
    }
    return nearest;
  }

private:
  void mapByPlacement(Ray& ray) const
  {
    const glm::dmat4& m = *scene_.worldToVolume;
    ray.origin = glm::dvec3(m * glm::dvec4(ray.origin, 1.0));
    ray.direction = glm::dvec3(m * glm::dvec4(ray.direction, 0.0));
  }

  const SceneEmbedding& scene_;
  const glm::dvec3 origin_, inverseSpacing_;
  const bool changesRays_;
  /// The crop boxes in index space, where the slab test of Ray.h clips the ray to them.
  std::vector<std::pair<glm::dvec3, glm::dvec3>> cropCells_;
};

} // namespace isokd::detail
