// Ray caster: tiles of pixels over OpenMP threads (dynamic schedule), typed per render.
#include "isokd/RayCaster.h"

#include "isokd/PacketTraversal.h"
#include "isokd/Threads.h"

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <omp.h>

namespace isokd
{

namespace
{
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
} // namespace

glm::dvec3 shadeHit(const glm::dvec3& gradientWorld, const glm::dvec3& rayDirection, const glm::dvec3& color,
  const Shading& shading, const glm::dvec3& hitPoint)
{
  if (!shading.enabled)
  {
    return color;
  }
  const double length = glm::length(gradientWorld);
  const glm::dvec3 toEye = -rayDirection;
  if (!(length > 0.0) || !std::isfinite(length))
  {
    // A flat spot of the field, or a gradient beyond double range (corner differences or tiny
    // spacings overflow): no usable normal.
    return color * (shading.ambient + shading.diffuse);
  }
  // Two-sided surface: the normal faces the viewer.
  glm::dvec3 normal = gradientWorld / length;
  if (glm::dot(normal, toEye) < 0.0)
  {
    normal = -normal;
  }
  if (shading.lights.empty())
  {
    // Headlight: light and view along -ray, so the half vector is the view vector.
    const double cosine = glm::dot(normal, toEye);
    const double specular = shading.specular * power(cosine, shading.specularPower);
    return color * (shading.ambient + shading.diffuse * cosine) + glm::dvec3(specular);
  }
  glm::dvec3 result = color * shading.ambient;
  for (const Light& light : shading.lights)
  {
    glm::dvec3 towardsLight = light.direction;
    double strength = light.intensity;
    if (light.positional)
    {
      const glm::dvec3 offset = light.position - hitPoint;
      const double distance = glm::length(offset);
      towardsLight = distance > 0.0 ? offset / distance : light.direction;
      const double falloff = light.attenuation.x + distance * (light.attenuation.y + distance * light.attenuation.z);
      strength = falloff > 0.0 ? strength / falloff : strength;
      if (light.coneAngle < 90.0)
      {
        const double spot = glm::dot(-towardsLight, -light.direction); // angle to the spot axis
        if (spot < std::cos(light.coneAngle * glm::pi<double>() / 180.0))
        {
          continue;
        }
        strength *= std::pow(spot, light.exponent);
      }
    }
    const double cosine = glm::dot(normal, towardsLight);
    if (cosine <= 0.0)
    {
      continue;
    }
    const glm::dvec3 half = glm::normalize(towardsLight + toEye);
    const double specular = shading.specular * power(std::max(0.0, glm::dot(normal, half)), shading.specularPower);
    result += strength * light.color * (color * (shading.diffuse * cosine) + glm::dvec3(specular));
  }
  return result;
}

double windowDepthOf(const glm::dmat4& worldToClip, const glm::dvec3& point)
{
  const glm::dvec4 clip = worldToClip * glm::dvec4(point, 1.0);
  return std::clamp(0.5 * clip.z / clip.w + 0.5, 0.0, 1.0);
}

double distanceAtWindowDepth(const glm::dmat4& clipToWorld, const Ray& ray, double ndcX, double ndcY, double depth)
{
  const glm::dvec4 world = clipToWorld * glm::dvec4(ndcX, ndcY, 2.0 * depth - 1.0, 1.0);
  return glm::dot(glm::dvec3(world) / world.w - ray.origin, ray.direction);
}

namespace
{
std::uint8_t toByte(double v)
{
  // Written so that NaN gives 0 (std::clamp passes NaN through, and NaN to an integer is UB).
  const double clamped = v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0;
  return std::uint8_t(clamped * 255.0 + 0.5); // round half up, as lround for v >= 0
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
    if (!(s.opacity >= 0.0 && s.opacity <= 1.0))
    {
      throw InvalidInput("surface opacities must lie in [0, 1]");
    }
  }
  if (settings.scene.worldToVolume && !allFinite(*settings.scene.worldToVolume))
  {
    throw InvalidInput("the volume's world-to-data matrix is singular or not finite");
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

/// The ray of one pixel in volume coordinates, limited by opaque geometry and clipping
/// planes; false when nothing of it is left.
bool placeRay(const Ray& world, std::size_t pixel, const SceneEmbedding& scene, Ray& out)
{
  out = world;
  if (!scene.maxDistance.empty())
  {
    out.tMax = std::min(out.tMax, double(scene.maxDistance[pixel]));
  }
  for (const glm::dvec4& plane : scene.clipPlanes)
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
  if (scene.worldToVolume)
  {
    const glm::dmat4& m = *scene.worldToVolume;
    out.origin = glm::dvec3(m * glm::dvec4(world.origin, 1.0));
    out.direction = glm::dvec3(m * glm::dvec4(world.direction, 0.0));
  }
  return out.tMin <= out.tMax;
}

#pragma omp declare reduction(sum:TraversalCounters : omp_out += omp_in)

template<class T>
RenderStatistics renderTyped(const VolumeView& volume, const Accelerator& accelerator, const RayGenerator& rays,
  const RenderSettings& settings, RenderedImage& image)
{
  const TypedVolume<T> typed(volume);
  const SceneEmbedding& scene = settings.scene;
  const CellBox cells = volume.cells();
  std::vector<double> isoValues;
  for (const IsoSurface& s : settings.surfaces)
  {
    isoValues.push_back(s.value);
  }
  HitQuery query(accelerator, settings.method, std::move(isoValues));
  if (settings.coherentPackets && query.acceleration == Acceleration::KdTree)
  {
    query.blockMasks = query.tree->cellBlockMasks(volume.scalars, query.isoValues.data(), query.isoCount);
  }

  const glm::dvec3 inverseSpacing = 1.0 / volume.spacing;
  // Crop boxes in index space, where the slab test of Ray.h clips the ray to them.
  std::vector<std::pair<glm::dvec3, glm::dvec3>> cropCells;
  for (const auto& box : scene.cropBoxes)
  {
    cropCells.emplace_back((box.first - volume.origin) * inverseSpacing, (box.second - volume.origin) * inverseSpacing);
  }
  auto traceCropped = [&](const Ray& r, TraversalCounters& counters, const std::pair<glm::dvec3, glm::dvec3>& crop)
  {
    IndexRay ray(r, volume.origin, inverseSpacing);
    if (!clipToBox(ray, crop.first, crop.second, ray.tMin, ray.tMax))
    {
      return Hit{};
    }
    return findFirstHit(typed, cells, ray, query, counters);
  };
  std::optional<glm::dmat4> worldToClip;
  if (scene.clipToWorld)
  {
    worldToClip = glm::inverse(*scene.clipToWorld);
  }
  const bool embedded =
    !scene.maxDistance.empty() || !scene.clipPlanes.empty() || scene.worldToVolume || !scene.cropBoxes.empty();
  // The first hit along a placed ray from its tMin on: in the visible crop regions, or the whole volume.
  auto traceFrom = [&](const Ray& placed, TraversalCounters& counters)
  {
    Hit nearest;
    for (const auto& box : cropCells)
    {
      const Hit candidate = traceCropped(placed, counters, box);
      if (candidate.found && candidate.t < nearest.t)
      {
        nearest = candidate;
      }
    }
    return cropCells.empty()
      ? findFirstHit(typed, cells, IndexRay(placed, volume.origin, inverseSpacing), query, counters)
      : nearest;
  };
  auto shade = [&](const Ray& worldRay, const Hit& hit)
  {
    double corners[8];
    typed.loadCorners(hit.cell[0], hit.cell[1], hit.cell[2], corners);
    glm::dvec3 gradient = trilinearGradient(corners, hit.local) / volume.spacing;
    if (scene.worldToVolume)
    {
      // Normals map with the inverse transpose of volume -> world, i.e. M^T for M = world -> volume.
      gradient = glm::transpose(glm::dmat3(*scene.worldToVolume)) * gradient;
    }
    return shadeHit(gradient, worldRay.direction, settings.surfaces[hit.isoIndex].color, settings.shading,
      worldRay.origin + hit.t * worldRay.direction);
  };
  // A crossing is left behind by this much before the ray goes on (in t: world distance), far
  // below a voxel and far above the root's rounding (1e-10 of a cell segment).
  const double stepPast =
    1e-7 * std::min({ std::fabs(volume.spacing.x), std::fabs(volume.spacing.y), std::fabs(volume.spacing.z) });
  // Front-to-back compositing of one pixel's crossings: colour and opacity so far.
  struct Accumulated
  {
    glm::dvec3 color{ 0.0 };
    double alpha = 0.0;
  };
  // Adds a crossing; true while the ray must go on (translucent surface, not yet saturated).
  auto composite = [&](Accumulated& acc, const Ray& worldRay, const Hit& hit)
  {
    const double opacity = settings.surfaces[hit.isoIndex].opacity;
    acc.color += (1.0 - acc.alpha) * opacity * shade(worldRay, hit);
    acc.alpha += (1.0 - acc.alpha) * opacity;
    return opacity < 1.0 && acc.alpha < 0.99;
  };
  // Where the ray goes on after a crossing at t.
  auto onwardFrom = [&](double t) { return t + std::max(stepPast, 1e-15 * t); };
  // Writes colour (over the background), depth and surface of a pixel; 1 for a hit, else 0.
  auto writePixel = [&](std::size_t pixel, const Ray& worldRay, const Hit& first, const Accumulated& acc) -> int
  {
    const glm::dvec3 color = acc.color + (1.0 - acc.alpha) * settings.background;
    if (first.found)
    {
      image.depth[pixel] = float(first.t);
      image.surface[pixel] = std::int8_t(first.isoIndex);
      if (worldToClip)
      {
        image.windowDepth[pixel] = float(windowDepthOf(*worldToClip, worldRay.origin + first.t * worldRay.direction));
      }
    }
    std::uint8_t* p = &image.rgba[4 * pixel];
    p[0] = toByte(color.r);
    p[1] = toByte(color.g);
    p[2] = toByte(color.b);
    p[3] = first.found ? toByte(acc.alpha) : 0;
    return first.found ? 1 : 0;
  };
  // Packets of 8x8 rays, or single rays (the reference path, whose counters are the talk's).
  const int packetSide = settings.coherentPackets ? 8 : 1;
  static_assert(8 * 8 <= MaxPacketRays, "a block fits one packet");
  // Tiles of whole blocks: the packets are the image's fixed 8x8 grid whatever the tile size, so
  // counters (packet node tests) do not depend on it either.
  const int tile = (settings.tileSize + packetSide - 1) / packetSide * packetSide;
  const int rx0 = std::clamp(scene.region.x0, 0, image.width), rx1 = std::clamp(scene.region.x1, rx0, image.width);
  const int ry0 = std::clamp(scene.region.y0, 0, image.height), ry1 = std::clamp(scene.region.y1, ry0, image.height);
  const int tilesX = (rx1 - rx0 + tile - 1) / tile, tilesY = (ry1 - ry0 + tile - 1) / tile;
  const int tileCount = tilesX * tilesY;
  std::atomic<int> tilesDone{ 0 };
  std::exception_ptr progressError; // written by thread 0 only
  TraversalCounters total;
  std::int64_t hitCount = 0;

#pragma omp parallel for schedule(dynamic, 1) num_threads(resolveThreads(settings.threads)) \
  reduction(sum : total) reduction(+ : hitCount)
  for (int t = 0; t < tileCount; ++t)
  {
    TraversalCounters counters;
    const int x0 = rx0 + (t % tilesX) * tile, y0 = ry0 + (t / tilesX) * tile;
    const int x1 = std::min(x0 + tile, rx1), y1 = std::min(y0 + tile, ry1);
    // Blocks of PacketSide^2 pixels, their rays traced as one packet (the same hits as one by one).
    // The per-packet arrays live per tile: each packet writes what it reads.
    std::size_t pixels[MaxPacketRays];
    Ray worldRays[MaxPacketRays], placedRays[MaxPacketRays];
    Hit hits[MaxPacketRays], packetHits[MaxPacketRays];
    IndexRay packet[MaxPacketRays];
    int packetPixel[MaxPacketRays];
    Accumulated acc[MaxPacketRays];
    for (int by = y0; by < y1; by += packetSide)
    {
      for (int bx = x0; bx < x1; bx += packetSide)
      {
        int count = 0, traced = 0;
        for (int y = by; y < std::min(by + packetSide, y1); ++y)
        {
          for (int x = bx; x < std::min(bx + packetSide, x1); ++x, ++count)
          {
            pixels[count] = std::size_t(y) * image.width + x;
            worldRays[count] = rays.ray(x, y);
            hits[count] = Hit{};
            if (embedded && !placeRay(worldRays[count], pixels[count], scene, placedRays[count]))
            {
              continue; // nothing of this ray is left to trace
            }
            const Ray& placed = embedded ? placedRays[count] : worldRays[count];
            if (cropCells.empty())
            {
              packet[traced] = IndexRay(placed, volume.origin, inverseSpacing);
              packetPixel[traced++] = count;
            }
            else
            {
              hits[count] = traceFrom(placed, counters);
            }
          }
        }
        for (int n = 0; n < count; ++n)
        {
          acc[n] = Accumulated{};
        }
        // The packet's crossings are composited front to back as they are found; a ray goes on
        // behind a translucent surface.
        findFirstHits(typed, cells, packet, traced, query, counters, packetHits,
          [&](int r, const Hit& hit, double& tMin)
          {
            const int n = packetPixel[r];
            tMin = onwardFrom(hit.t);
            return composite(acc[n], worldRays[n], hit);
          });
        for (int r = 0; r < traced; ++r)
        {
          hits[packetPixel[r]] = packetHits[r];
        }
        if (!cropCells.empty())
        {
          for (int n = 0; n < count; ++n)
          {
            Ray from = embedded ? placedRays[n] : worldRays[n];
            for (Hit hit = hits[n]; hit.found && composite(acc[n], worldRays[n], hit);)
            {
              from.tMin = onwardFrom(hit.t);
              hit = from.tMin <= from.tMax ? traceFrom(from, counters) : Hit{};
            }
          }
        }
        for (int n = 0; n < count; ++n)
        {
          hitCount += writePixel(pixels[n], worldRays[n], hits[n], acc[n]);
        }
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
        settings.progress(double(done) / tileCount);
      }
      catch (...)
      {
        progressError = std::current_exception();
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

RenderResult render(
  const VolumeView& volume, const Accelerator& accelerator, const Camera& camera, const RenderSettings& settings)
{
  checkSettings(volume, accelerator, settings);
  const RayGenerator rays = settings.scene.clipToWorld
    ? RayGenerator(camera, settings.width, settings.height, *settings.scene.clipToWorld)
    : RayGenerator(camera, settings.width, settings.height);
  const auto start = std::chrono::steady_clock::now();
  RenderResult result;
  RenderedImage& image = result.image;
  image.width = settings.width;
  image.height = settings.height;
  const std::size_t pixels = std::size_t(settings.width) * settings.height;
  image.rgba.assign(4 * pixels, 0);
  if (settings.scene.region.x0 > 0 || settings.scene.region.y0 > 0 || settings.scene.region.x1 < settings.width ||
    settings.scene.region.y1 < settings.height)
  {
    // Pixels outside the traced region show the background, as traced misses do.
    const std::uint8_t background[4] = { toByte(settings.background.r), toByte(settings.background.g),
      toByte(settings.background.b), 0 };
    for (std::size_t p = 0; p < pixels; ++p)
    {
      std::memcpy(&image.rgba[4 * p], background, 4);
    }
  }
  image.depth.assign(pixels, std::numeric_limits<float>::infinity());
  image.surface.assign(pixels, -1);
  if (settings.scene.clipToWorld)
  {
    image.windowDepth.assign(pixels, 1.0f);
  }
  result.statistics = dispatchScalarType(
    volume.type, [&](auto tag) { return renderTyped<decltype(tag)>(volume, accelerator, rays, settings, image); });
  result.statistics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

} // namespace isokd
