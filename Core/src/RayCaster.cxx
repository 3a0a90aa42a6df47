// Ray caster: checks, shading, window depths, and the frame: the pixels outside the traced
// region, then the kernel of the widest instruction set allowed (kernels/FrameKernel.h).
#include "isokd/RayCaster.h"

#include "kernels/FrameJob.h"
#include "kernels/FrameSettings.h"
#include "kernels/PixelWriting.h"
#include "kernels/Shade.h"

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace isokd
{

glm::dvec3 shadeHit(const glm::dvec3& gradientWorld, const glm::dvec3& rayDirection, const glm::dvec3& color,
  const Shading& shading, const glm::dvec3& hitPoint)
{
  const double gradient[3] = { gradientWorld.x, gradientWorld.y, gradientWorld.z };
  const double direction[3] = { rayDirection.x, rayDirection.y, rayDirection.z };
  const double surface[3] = { color.x, color.y, color.z }, point[3] = { hitPoint.x, hitPoint.y, hitPoint.z };
  double shaded[3];
  detail::shadeOf(gradient, direction, surface, shading, point, shaded);
  return { shaded[0], shaded[1], shaded[2] };
}

double windowDepthOf(const glm::dmat4& worldToClip, const glm::dvec3& point)
{
  const double p[3] = { point.x, point.y, point.z };
  return detail::windowDepthIn(worldToClip, p);
}

double distanceAtWindowDepth(const glm::dmat4& clipToWorld, const Ray& ray, double ndcX, double ndcY, double depth)
{
  const glm::dvec4 world = clipToWorld * glm::dvec4(ndcX, ndcY, 2.0 * depth - 1.0, 1.0);
  return glm::dot(glm::dvec3(world) / world.w - ray.origin, ray.direction);
}

InstructionSet widestInstructionSet()
{
#if defined(ISOKD_X86_KERNELS)
  static const InstructionSet widest = []
  {
    __builtin_cpu_init(); // (the checks include the operating system's support for the registers)
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512vl"))
    {
      return InstructionSet::Avx512;
    }
    return __builtin_cpu_supports("avx2") ? InstructionSet::Avx2 : InstructionSet::Sse2;
  }();
  return widest;
#else
  return InstructionSet::Sse2;
#endif
}

namespace detail
{
void checkSettings(const VolumeView& volume, const Accelerator& accelerator, const RenderSettings& settings)
{
  volume.validate();
  if (settings.surfaces.empty())
  {
    throw InvalidInput("no iso-value given");
  }
  if (settings.surfaces.size() > 127)
  {
    throw InvalidInput("at most 127 iso-surfaces can be rendered at once");
  }
  for (const IsoSurface& s : settings.surfaces)
  {
    if (!std::isfinite(s.value))
    {
      throw InvalidInput("iso-values must be finite");
    }
    if (!(s.opacity >= 0.0 && s.opacity <= 1.0))
    {
      throw InvalidInput("surface opacities must lie in [0, 1]");
    }
  }
  if (settings.scene.worldToVolume && !allFinite(*settings.scene.worldToVolume))
  {
    throw InvalidInput("the volume's world-to-data matrix is singular or not finite");
  }
  if (settings.scene.worldToVolume && !isAffine(*settings.scene.worldToVolume))
  {
    throw InvalidInput("the volume's world-to-data matrix is projective (its last row is not 0 0 0 1)");
  }
  if (!settings.scene.maxDistance.empty() &&
    settings.scene.maxDistance.size() != std::size_t(settings.width) * std::size_t(settings.height))
  {
    throw InvalidInput("the opaque-geometry distances need one value per pixel");
  }
  if (settings.tileSize < 1)
  {
    throw InvalidInput("tile size must be positive");
  }
  const Shading& shading = settings.shading;
  if (!std::isfinite(shading.ambient) || !std::isfinite(shading.diffuse) || !std::isfinite(shading.specular) ||
    !std::isfinite(shading.specularPower))
  {
    throw InvalidInput("shading parameters (ambient, diffuse, specular, specular power) must be finite");
  }
  if (shading.ambientOcclusionSamples < 0 || shading.ambientOcclusionSamples > 256)
  {
    throw InvalidInput(
      "ambient occlusion takes 0 to 256 samples, got " + std::to_string(shading.ambientOcclusionSamples));
  }
  if (!(shading.ambientOcclusionRadius >= 0.0) || !std::isfinite(shading.ambientOcclusionRadius))
  {
    throw InvalidInput("the ambient occlusion radius must be finite and not negative (0: a tenth of the diagonal)");
  }
  if (shading.shadows && shading.lights.size() > std::size_t(MaxShadowLights))
  {
    throw InvalidInput("shadows are cast by at most " + std::to_string(MaxShadowLights) + " lights, got " +
      std::to_string(shading.lights.size()));
  }
  if ((accelerator.acceleration == Acceleration::KdTree && (!accelerator.tree || accelerator.tree->empty())) ||
    (accelerator.acceleration == Acceleration::UniformGrid && (!accelerator.grid || accelerator.grid->empty())))
  {
    throw InvalidInput(
      std::string("acceleration '") + nameOf(accelerator.acceleration) + "' requested but its structure was not built");
  }
  if (accelerator.acceleration == Acceleration::KdTree && accelerator.tree->rootBox().hi != volume.cells().hi)
  {
    throw InvalidInput("the kD-tree was built for a volume of other dimensions");
  }
}

PixelRect tracedRegion(const RenderSettings& settings)
{
  const PixelRect& region = settings.scene.region;
  PixelRect r;
  r.x0 = std::clamp(region.x0, 0, settings.width);
  r.x1 = std::clamp(region.x1, r.x0, settings.width);
  r.y0 = std::clamp(region.y0, 0, settings.height);
  r.y1 = std::clamp(region.y1, r.y0, settings.height);
  return r;
}

} // namespace detail

namespace
{
/// The kernel a frame runs: the CPU's widest, at most the settings' and ISOKD_ISA's.
InstructionSet kernelFor(const RenderSettings& settings)
{
  InstructionSet isa = std::min(widestInstructionSet(), settings.instructionSet);
  if (const char* forced = std::getenv("ISOKD_ISA"); forced && *forced)
  {
    isa = std::min(isa, parseName<InstructionSet>(forced)); // a bad name: InvalidInput naming the choices
  }
  return isa;
}

RenderStatistics traceFrame(InstructionSet isa, const detail::FrameJob& job)
{
  switch (isa)
  {
#if defined(ISOKD_X86_KERNELS)
    case InstructionSet::Avx512:
      return detail::traceFrameAvx512(job);
    case InstructionSet::Avx2:
      return detail::traceFrameAvx2(job);
#endif
    default:
      return detail::traceFrameSse2(job);
  }
}

/// The pixels outside the traced region as background, as traced misses are.
void fillOutsideRegion(RenderedImage& image, const RenderSettings& settings)
{
  const PixelRect r = image.traced;
  const std::array<std::uint8_t, 4> background = detail::backgroundBytes(settings.background);
  auto fill = [&](std::size_t from, std::size_t to) { detail::fillBackground(image, from, to - from, background); };
  const std::size_t width = std::size_t(settings.width);
  fill(0, r.y0 * width); // the rows below the region ...
  for (int y = r.y0; y < r.y1; ++y)
  {
    fill(y * width, y * width + r.x0); // ... left and right of it ...
    fill(y * width + r.x1, (y + 1) * width);
  }
  fill(r.y1 * width, settings.height * width); // ... and above it
}

} // namespace

RenderResult render(const VolumeView& volume, const Accelerator& accelerator, const Camera& camera,
  const RenderSettings& settings, RenderedImage recycled)
{
  detail::checkSettings(volume, accelerator, settings);
  const InstructionSet isa = kernelFor(settings);
  const RayGenerator rays = settings.scene.clipToWorld
    ? RayGenerator(camera, settings.width, settings.height, *settings.scene.clipToWorld)
    : RayGenerator(camera, settings.width, settings.height);
  const auto start = std::chrono::steady_clock::now();
  RenderResult result;
  RenderedImage& image = result.image;
  image = std::move(recycled);
  image.width = settings.width;
  image.height = settings.height;
  const std::size_t pixels = std::size_t(settings.width) * settings.height;
  // Left unset here: the traced region's pixels are written by its tiles (in parallel),
  // the others are background.
  image.rgba.resize(4 * pixels);
  image.depth.resize(pixels);
  image.surface.resize(pixels);
  if (settings.scene.clipToWorld)
  {
    image.windowDepth.resize(pixels);
  }
  else
  {
    image.windowDepth.clear();
  }
  image.hitCell.resize(settings.recordHitCells ? pixels : 0);
  image.nearestPoint.resize(settings.recordHitCells ? pixels : 0);
  image.traced = detail::tracedRegion(settings);
  fillOutsideRegion(image, settings);
  result.statistics = traceFrame(isa, detail::FrameJob{ volume, accelerator, rays, settings, image });
  result.statistics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

} // namespace isokd
