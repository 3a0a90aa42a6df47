#include "kernels/RayPlacement.h"

#include <glm/geometric.hpp>

#include <algorithm>

namespace isokd::detail
{

RayPlacement::RayPlacement(const VolumeView& volume, const SceneEmbedding& scene)
  : scene_(scene)
  , origin_(volume.origin)
  , inverseSpacing_(1.0 / volume.spacing)
  , changesRays_(
      !scene.maxDistance.empty() || !scene.clipPlanes.empty() || scene.worldToVolume || !scene.cropBoxes.empty())
{
  for (const auto& box : scene.cropBoxes)
  {
    cropCells_.emplace_back((box.first - origin_) * inverseSpacing_, (box.second - origin_) * inverseSpacing_);
  }
}

bool RayPlacement::place(const Ray& world, std::size_t pixel, Ray& out) const
{
  Ray limited = world;
  if (!scene_.maxDistance.empty())
  {
    limited.tMax = std::min(limited.tMax, double(scene_.maxDistance[pixel]));
  }
  return placeSecondary(limited, out);
}

bool RayPlacement::placeSecondary(const Ray& world, Ray& out) const
{
  out = world;
  for (const glm::dvec4& plane : scene_.clipPlanes)
  {
    const glm::dvec3 normal(plane);
    const double side = glm::dot(normal, world.origin) + plane.w, rate = glm::dot(normal, world.direction);
    if (rate == 0.0)
    {
      if (side < 0.0)
      {
        return false;
      }
      continue;
    }
    const double t = -side / rate;
    if (rate > 0.0)
    {
      out.tMin = std::max(out.tMin, t);
    }
    else
    {
      out.tMax = std::min(out.tMax, t);
    }
  }
  if (scene_.worldToVolume)
  {
    mapByPlacement(out);
  }
  return out.tMin <= out.tMax;
}

} // namespace isokd::detail
