// Ray caster: checks, shading, window depths, and the frame: tiles of 8x8-pixel blocks (in groups
// of 4x4 whose packets descend the tree together) over OpenMP threads (dynamic schedule), each
// block traced by FrameTracer.h, typed once per render.
#include "isokd/RayCaster.h"

#include "isokd/Threads.h"
#include "kernels/FrameSettings.h"
#include "kernels/FrameTracer.h"
#include "kernels/Shade.h"

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <omp.h>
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

#pragma omp declare reduction(sum:TraversalCounters : omp_out += omp_in)

/// The traced region in square tiles of whole groups of pixel blocks (`step` pixels a side):
/// the packets and their groups are the image's fixed grids whatever the tile size, so counters
/// (node tests) do not depend on it either. The tiles in row-major order are dealt out from one
/// band per thread in turn: the tiles the threads take at the same moment lie in different
/// bands, not side by side, where they would write the same cache lines.
struct TileGrid
{
  TileGrid(const PixelRect& traced, int tileSize, int step, int threads)
    : region(traced)
  {
    // A tile larger than the region is the region: clamped first, so rounding up cannot overflow.
    const int wanted = std::min(tileSize, std::max(region.x1 - region.x0, region.y1 - region.y0) + step);
    tile = (wanted + step - 1) / step * step;
    tilesX = (region.x1 - region.x0 + tile - 1) / tile;
    count = tilesX * ((region.y1 - region.y0 + tile - 1) / tile);
    bands = std::max(1, std::min(threads, count));
    bandTiles = (count + bands - 1) / bands;
  }
  int slots() const { return bands * bandTiles; }
  /// The tile dealt out in slot t; -1 for the last band's unused slots.
  int tileOfSlot(int t) const
  {
    const int index = (t % bands) * bandTiles + t / bands;
    return index < count ? index : -1;
  }
  PixelRect rect(int index) const
  {
    PixelRect r;
    r.x0 = region.x0 + (index % tilesX) * tile;
    r.y0 = region.y0 + (index / tilesX) * tile;
    r.x1 = std::min(r.x0 + tile, region.x1);
    r.y1 = std::min(r.y0 + tile, region.y1);
    return r;
  }

  PixelRect region;
  int tile, tilesX, count, bands, bandTiles;
};

template<class T>
RenderStatistics renderTyped(const VolumeView& volume, const Accelerator& accelerator, const RayGenerator& rays,
  const RenderSettings& settings, RenderedImage& image)
{
  using Tracer = detail::FrameTracer<T>;
  const Tracer tracer(volume, accelerator, rays, settings, image);
  const bool packets = settings.coherentPackets;
  const int step = packets ? Tracer::GroupSide : 1;
  const int threads = resolveThreads(settings.threads);
  const TileGrid tiles(image.traced, settings.tileSize, step, threads);
  std::atomic<int> tilesDone{ 0 };
  std::exception_ptr progressError; // written by thread 0 only
  TraversalCounters total;
  std::int64_t hitCount = 0;

#pragma omp parallel num_threads(threads) reduction(sum : total) reduction(+ : hitCount)
  {
    // The arrays a thread's blocks work in, made once per thread (each block writes what it
    // reads; default-initialised: nothing is zeroed).
    const std::unique_ptr<typename Tracer::Buffers[]> buffers(new typename Tracer::Buffers[MaxGroupPackets]);
#pragma omp for schedule(dynamic, 1)
    for (int t = 0; t < tiles.slots(); ++t)
    {
      const int index = tiles.tileOfSlot(t);
      if (index < 0)
      {
        continue;
      }
      TraversalCounters counters;
      const PixelRect r = tiles.rect(index);
      // Groups of blocks of PacketSide^2 pixels, each block's rays traced as one packet (the
      // same hits as one by one), the group's packets descending the tree together; or single rays.
      for (int by = r.y0; by < r.y1; by += step)
      {
        for (int bx = r.x0; bx < r.x1; bx += step)
        {
          hitCount += packets ? tracer.traceGroup(bx, by, r.x1, r.y1, buffers.get(), counters)
                              : tracer.tracePixel(bx, by, buffers[0], counters);
        }
      }
      total += counters;
      const int done = ++tilesDone;
      if (settings.progress && omp_get_thread_num() == 0 && !progressError)
      {
        // An exception must not leave the OpenMP region (that terminates the process): keep it,
        // stop reporting, and rethrow it once the region has ended.
        try
        {
          settings.progress(double(done) / tiles.count);
        }
        catch (...)
        {
          progressError = std::current_exception();
        }
      }
    }
  }
  if (progressError)
  {
    std::rethrow_exception(progressError);
  }
  if (settings.progress)
  {
    settings.progress(1.0); // thread 0 may not have finished the last tile
  }
  RenderStatistics statistics;
  statistics.counters = total;
  statistics.hits = hitCount;
  statistics.rays = std::int64_t(image.width) * image.height;
  return statistics;
}
} // namespace

RenderResult render(const VolumeView& volume, const Accelerator& accelerator, const Camera& camera,
  const RenderSettings& settings, RenderedImage recycled)
{
  detail::checkSettings(volume, accelerator, settings);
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
  result.statistics = dispatchScalarType(
    volume.type, [&](auto tag) { return renderTyped<decltype(tag)>(volume, accelerator, rays, settings, image); });
  result.statistics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

} // namespace isokd
