// pickFirstHit: one ray, traced as the frame's single-ray path traces it.
#include "isokd/Picking.h"

#include "kernels/FrameSettings.h"
#include "kernels/FrameTracer.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace isokd
{

PickedPoint pickFirstHit(const VolumeView& volume, const Accelerator& accelerator, const Camera& camera,
  const RenderSettings& settings, double x, double y)
{
  detail::checkSettings(volume, accelerator, settings);
  if (!(x >= 0.0 && x <= settings.width && y >= 0.0 && y <= settings.height))
  {
    throw InvalidInput("the picked point (" + std::to_string(x) + ", " + std::to_string(y) + ") lies outside the " +
      std::to_string(settings.width) + "x" + std::to_string(settings.height) + " image");
  }
  const RayGenerator rays = settings.scene.clipToWorld
    ? RayGenerator(camera, settings.width, settings.height, *settings.scene.clipToWorld)
    : RayGenerator(camera, settings.width, settings.height);
  PickedPoint picked;
  picked.ray = rays.rayAt(x, y);
  // The pixel holding the point (its right and top edges belong to the last column and row).
  const int px = std::min(int(x), settings.width - 1), py = std::min(int(y), settings.height - 1);
  const PixelRect region = detail::tracedRegion(settings);
  if (px < region.x0 || px >= region.x1 || py < region.y0 || py >= region.y1)
  {
    return picked; // render() leaves this pixel as background
  }
  // One ray needs no packets (nor their block masks): the single-ray path, which finds the
  // packets' hits to the last bit.
  RenderSettings single = settings;
  single.coherentPackets = false;
  RenderedImage unused;
  const std::size_t pixel = std::size_t(py) * settings.width + px;
  Hit hit;
  dispatchScalarType(volume.type,
    [&](auto tag)
    {
      const detail::FrameTracer<decltype(tag)> tracer(volume, accelerator, rays, single, unused);
      TraversalCounters counters;
      hit = tracer.firstHitAlong(picked.ray, pixel, picked.gradient, counters);
    });
  if (!hit.found)
  {
    return picked;
  }
  picked.hit = true;
  picked.distance = hit.t;
  picked.position = picked.ray.origin + hit.t * picked.ray.direction;
  picked.surface = hit.isoIndex;
  picked.cell = hit.cell;
  const double length = glm::length(picked.gradient);
  if (length > 0.0 && std::isfinite(length))
  {
    picked.normal = picked.gradient / length;
    if (glm::dot(picked.normal, picked.ray.direction) > 0.0)
    {
      picked.normal = -picked.normal;
    }
  }
  return picked;
}

} // namespace isokd
