// Ray caster: tiles of pixels over OpenMP threads (dynamic schedule), typed per render.
#include "isokd/RayCaster.h"

#include "isokd/Threads.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <omp.h>

namespace isokd
{

const char* accelerationName(Acceleration acceleration)
{
  switch (acceleration)
  {
    case Acceleration::None:
      return "none";
    case Acceleration::UniformGrid:
      return "grid";
    case Acceleration::KdTree:
      return "kdtree";
  }
  return "unknown";
}

Acceleration parseAcceleration(const char* name)
{
  for (Acceleration a : { Acceleration::None, Acceleration::UniformGrid, Acceleration::KdTree })
  {
    if (std::string(name) == accelerationName(a))
    {
      return a;
    }
  }
  throw InvalidInput(std::string("unknown acceleration '") + name + "' (expected kdtree, grid or none)");
}

namespace
{
double power(double x, double p);
}

glm::dvec3 shadeHit(
  const glm::dvec3& gradientWorld, const glm::dvec3& rayDirection, const glm::dvec3& color, const Shading& shading)
{
  if (!shading.enabled)
  {
    return color;
  }
  const double length = glm::length(gradientWorld);
  if (!(length > 0.0))
  {
    return color * (shading.ambient + shading.diffuse); // flat spot of the field: no normal
  }
  // Two-sided surface: the normal faces the viewer. Headlight: light and view along -ray.
  glm::dvec3 normal = gradientWorld / length;
  const glm::dvec3 toEye = -rayDirection;
  double cosine = glm::dot(normal, toEye);
  if (cosine < 0.0)
  {
    cosine = -cosine;
  }
  // With the light at the eye the half vector equals the view vector.
  const double specular = shading.specular * power(cosine, shading.specularPower);
  return color * (shading.ambient + shading.diffuse * cosine) + glm::dvec3(specular);
}

namespace
{
std::uint8_t toByte(double v)
{
  return std::uint8_t(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5); // round half up, as lround for v >= 0
}

/// x^p, by repeated squaring for the usual integer exponents (std::pow otherwise).
double power(double x, double p)
{
  if (p >= 0.0 && p <= 128.0 && p == std::floor(p))
  {
    double result = 1.0;
    for (unsigned n = unsigned(p); n; n >>= 1, x *= x)
    {
      result = (n & 1u) ? result * x : result;
    }
    return result;
  }
  return std::pow(x, p);
}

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
  }
  if (settings.tileSize < 1)
  {
    throw InvalidInput("tile size must be positive");
  }
  if ((accelerator.acceleration == Acceleration::KdTree && (!accelerator.tree || accelerator.tree->empty())) ||
    (accelerator.acceleration == Acceleration::UniformGrid && (!accelerator.grid || accelerator.grid->empty())))
  {
    throw InvalidInput(std::string("acceleration '") + accelerationName(accelerator.acceleration) +
      "' requested but its structure was not built");
  }
  if (accelerator.acceleration == Acceleration::KdTree && accelerator.tree->rootBox().hi != volume.cells().hi)
  {
    throw InvalidInput("the kD-tree was built for a volume of other dimensions");
  }
}

template<class T>
RenderStatistics renderTyped(const VolumeView& volume, const Accelerator& accelerator, const RayGenerator& rays,
  const RenderSettings& settings, RenderedImage& image)
{
  const TypedVolume<T> typed(volume);
  const CellBox cells = volume.cells();
  std::vector<double> isoValues;
  for (const IsoSurface& s : settings.surfaces)
  {
    isoValues.push_back(s.value);
  }
  const HitQuery query{ accelerator.acceleration, accelerator.grid, accelerator.tree, settings.method, isoValues.data(),
    int(isoValues.size()) };

  const glm::dvec3 inverseSpacing = 1.0 / volume.spacing;
  const int tile = settings.tileSize;
  const int tilesX = (image.width + tile - 1) / tile, tilesY = (image.height + tile - 1) / tile;
  const int tileCount = tilesX * tilesY;
  std::atomic<int> tilesDone{ 0 };
  std::int64_t intersectCalls = 0, rayBoxTests = 0, volumeAccesses = 0, cellsVisited = 0, hits = 0;

#pragma omp parallel for schedule(dynamic, 1) num_threads(resolveThreads(settings.threads)) \
  reduction(+ : intersectCalls, rayBoxTests, volumeAccesses, cellsVisited, hits)
  for (int t = 0; t < tileCount; ++t)
  {
    TraversalCounters counters;
    const int x0 = (t % tilesX) * tile, y0 = (t / tilesX) * tile;
    const int x1 = std::min(x0 + tile, image.width), y1 = std::min(y0 + tile, image.height);
    for (int y = y0; y < y1; ++y)
    {
      for (int x = x0; x < x1; ++x)
      {
        const std::size_t pixel = std::size_t(y) * image.width + x;
        const Ray worldRay = rays.ray(x, y);
        const IndexRay ray(worldRay, volume.origin, inverseSpacing);
        const Hit hit = findFirstHit(typed, cells, ray, query, counters);
        glm::dvec3 color = settings.background;
        if (hit.found)
        {
          ++hits;
          const glm::dvec3 gradient = trilinearGradient(hit.corners, hit.local) / volume.spacing;
          color = shadeHit(gradient, worldRay.direction, settings.surfaces[hit.isoIndex].color, settings.shading);
          image.depth[pixel] = float(hit.t);
          image.surface[pixel] = std::int8_t(hit.isoIndex);
        }
        std::uint8_t* p = &image.rgba[4 * pixel];
        p[0] = toByte(color.r);
        p[1] = toByte(color.g);
        p[2] = toByte(color.b);
        p[3] = hit.found ? 255 : 0;
      }
    }
    intersectCalls += counters.intersectCalls;
    rayBoxTests += counters.rayBoxTests;
    volumeAccesses += counters.volumeAccesses;
    cellsVisited += counters.cellsVisited;
    const int done = ++tilesDone;
    if (settings.progress && omp_get_thread_num() == 0)
    {
      settings.progress(double(done) / tileCount);
    }
  }
  RenderStatistics statistics;
  statistics.counters = { intersectCalls, rayBoxTests, volumeAccesses, cellsVisited };
  statistics.hits = hits;
  statistics.rays = std::int64_t(image.width) * image.height;
  return statistics;
}
} // namespace

RenderResult render(
  const VolumeView& volume, const Accelerator& accelerator, const Camera& camera, const RenderSettings& settings)
{
  checkSettings(volume, accelerator, settings);
  const RayGenerator rays(camera, settings.width, settings.height);
  const auto start = std::chrono::steady_clock::now();
  RenderResult result;
  RenderedImage& image = result.image;
  image.width = settings.width;
  image.height = settings.height;
  const std::size_t pixels = std::size_t(settings.width) * settings.height;
  image.rgba.assign(4 * pixels, 0);
  image.depth.assign(pixels, std::numeric_limits<float>::infinity());
  image.surface.assign(pixels, -1);
  result.statistics = dispatchScalarType(
    volume.type, [&](auto tag) { return renderTyped<decltype(tag)>(volume, accelerator, rays, settings, image); });
  result.statistics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

} // namespace isokd
