// One frame of the ray caster for one scalar type (RayCaster.cxx): what a frame computes once
// (the query, crop boxes in index space, the projection) and the work on one block of pixels:
// their rays generated and placed, traced as one packet, their crossings shaded and composited
// front to back, the pixels written.
#pragma once

#include "isokd/PacketTraversal.h"
#include "isokd/RayBundle.h"
#include "isokd/RayCaster.h"
#include "isokd/Shade.h"

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <optional>
#include <utility>
#include <vector>

namespace isokd::detail
{
/// A colour channel in [0, 1] as a byte's value (before the conversion, which truncates), for
/// one channel (V = double) or lanes of them; NaN gives 0.
template<class V>
__attribute__((always_inline)) inline V byteValueOf(V v)
{
  // Written so that NaN gives 0 (std::clamp passes NaN through, and NaN to an integer is UB).
  const V clamped = v > 0.0 ? (v < 1.0 ? v : splat<V>(1.0)) : V{};
  return clamped * 255.0 + 0.5; // round half up, as lround for v >= 0
}
inline std::uint8_t toByte(double v)
{
  return std::uint8_t(byteValueOf(v));
}
/// The RGBA bytes of a pixel that shows the background (alpha 0).
inline std::array<std::uint8_t, 4> backgroundBytes(const glm::dvec3& background)
{
  return { toByte(background.r), toByte(background.g), toByte(background.b), 0 };
}
/// Writes `count` pixels from `pixel` on (in one row of the image, or rows in a row) as showing
/// no surface: the background's bytes, depth +inf, surface -1 and window depth 1 (where the
/// image has window depths).
inline void fillBackground(
  RenderedImage& image, std::size_t pixel, std::size_t count, const std::array<std::uint8_t, 4>& background)
{
  std::uint8_t* rgba = &image.rgba[4 * pixel];
  for (std::size_t n = 0; n < count; ++n)
  {
    std::memcpy(rgba + 4 * n, background.data(), 4);
  }
  std::fill_n(&image.depth[pixel], count, float(Infinity));
  std::fill_n(&image.surface[pixel], count, std::int8_t(-1));
  if (!image.windowDepth.empty())
  {
    std::fill_n(&image.windowDepth[pixel], count, 1.0f);
  }
}
/// windowDepthOf (RayCaster.h) of a point, for one point (V = double) or lanes of points: glm's
/// product of the matrix and (point, 1), term by term, for the clip z and w.
template<class V>
__attribute__((always_inline)) inline V windowDepthIn(const glm::dmat4& m, const V point[3])
{
  // glm: (m[0] x + m[1] y) + (m[2] z + m[3] 1), and m[3] 1 is m[3].
  const V z = (m[0][2] * point[0] + m[1][2] * point[1]) + (m[2][2] * point[2] + m[3][2]);
  const V w = (m[0][3] * point[0] + m[1][3] * point[1]) + (m[2][3] * point[2] + m[3][3]);
  const V depth = 0.5 * z / w + 0.5;
  return depth < 0.0 ? V{} : (1.0 < depth ? splat<V>(1.0) : depth); // std::clamp to [0, 1]
}
/// `ray`'s origin and direction mapped by the placement `worldToVolume` (world -> volume).
inline void placeInVolume(Ray& ray, const glm::dmat4& worldToVolume)
{
  ray.origin = glm::dvec3(worldToVolume * glm::dvec4(ray.origin, 1.0));
  ray.direction = glm::dvec3(worldToVolume * glm::dvec4(ray.direction, 0.0));
}
/// The ray of one pixel in volume coordinates, limited by opaque geometry and clipping
/// planes; false when nothing of it is left.
bool placeRay(const Ray& world, std::size_t pixel, const SceneEmbedding& scene, Ray& out);

// Internal linkage (this header belongs to RayCaster.cxx alone): the traversal instantiated for
// the tracer's callbacks stays local to the library and is optimised as a whole.
namespace
{
template<class T>
class FrameTracer
{
public:
  /// Pixels per block edge: 8x8 packets, or single rays (the reference path, whose counters
  /// are the talk's).
  static constexpr int PacketSide = 8;
  static_assert(PacketSide * PacketSide <= MaxPacketRays, "a block fits one packet");

  /// The arrays one block works in, kept across the blocks a thread traces (each block writes what it reads).
  struct Buffers
  {
    /// What the crossings of a pixel added up to (set at its first: `composited`).
    struct Accumulated
    {
      glm::dvec3 color;
      double alpha;
    };
    std::size_t pixels[MaxPacketRays];
    RaysByComponent world; ///< the pixels' rays in world space
    Ray placedRays[MaxPacketRays];
    Hit packetHits[MaxPacketRays];   ///< the traced rays' first hits, in packet order
    Hit croppedHits[MaxPacketRays];  ///< the first hits of rays traced one by one (crop boxes)
    const Hit* hitOf[MaxPacketRays]; ///< each pixel's first hit, in one of the above (read where it hit)
    PacketRays packet;               ///< the traced rays in index space
    int packetPixel[MaxPacketRays];
    Accumulated acc[MaxPacketRays];
    std::uint64_t composited; ///< bit n: a crossing was added to acc[n] (an opaque first hit waits for shadeFirstHits)
    int width, height;        ///< the block's pixels
    std::size_t firstPixel;   ///< its lower left one
  };

  FrameTracer(const VolumeView& volume, const Accelerator& accelerator, const RayGenerator& rays,
    const RenderSettings& settings, RenderedImage& image)
    : volume_(volume)
    , typed_(volume)
    , cells_(volume.cells())
    , rays_(rays)
    , settings_(settings)
    , scene_(settings.scene)
    , image_(image)
    , query_(accelerator, settings.method, isoValuesOf(settings))
    , inverseSpacing_(1.0 / volume.spacing)
    , embedded_(
        !scene_.maxDistance.empty() || !scene_.clipPlanes.empty() || scene_.worldToVolume || !scene_.cropBoxes.empty())
    , background_(backgroundBytes(settings.background))
    // A crossing is left behind by this much before the ray goes on (in t: world distance): far
    // below a voxel and far above a simple root's error (refined to about 1e-12 of a cell
    // segment; a double root, refined only to a step of 1e-7 of the segment, may be off by as much).
    , stepPast_(
        1e-7 * std::min({ std::fabs(volume.spacing.x), std::fabs(volume.spacing.y), std::fabs(volume.spacing.z) }))
  {
    if (settings.coherentPackets && query_.acceleration == Acceleration::KdTree)
    {
      query_.blockMasks = query_.tree->cellBlockMasks(volume.scalars, query_.isoValues.data(), query_.isoCount);
    }
    // Crop boxes in index space, where the slab test of Ray.h clips the ray to them.
    for (const auto& box : scene_.cropBoxes)
    {
      cropCells_.emplace_back(
        (box.first - volume.origin) * inverseSpacing_, (box.second - volume.origin) * inverseSpacing_);
    }
    if (scene_.clipToWorld)
    {
      worldToClip_ = glm::inverse(*scene_.clipToWorld);
    }
    if (scene_.worldToVolume)
    {
      // Normals map with the inverse transpose of volume -> world, i.e. M^T for M = world -> volume.
      normalMatrix_ = glm::transpose(glm::dmat3(*scene_.worldToVolume));
    }
    // Groups of packets are culled as ray bundles against the tree first. The scene only
    // shortens the rays (opaque depth, clip planes, crop boxes) or maps them by an affine
    // placement (checkSettings refuses any other), which keeps a bundle's planes around its rays.
    cullGroups_ = bool(query_.blockMasks);
    hitPointsShaded_ = worldToClip_ ||
      std::any_of(settings.shading.lights.begin(), settings.shading.lights.end(),
        [](const Light& light) { return light.positional; });
  }

  /// Traces the block of pixels from (bx, by), `side` wide, cut at x1, y1; returns its hits.
  int traceBlock(int bx, int by, int x1, int y1, int side, Buffers& b, TraversalCounters& counters) const
  {
    placeRays(bx, by, x1, y1, side, b, counters);
    Compositing goOn{ *this, b };
    return writePixels(b, findFirstHits(typed_, cells_, b.packet, query_, counters, b.packetHits, goOn), counters);
  }

  /// Pixels per edge of a group of blocks (traceGroup).
  static constexpr int GroupSide = 4 * PacketSide;
  static_assert(
    (GroupSide / PacketSide) * (GroupSide / PacketSide) <= MaxGroupPackets, "a group's packets descend together");

  /// Traces the blocks of the group of pixels from (gx, gy), GroupSide wide, cut at x1, y1 (`b`:
  /// one Buffers per block), their packets descending the tree together where they can
  /// (findFirstHitsOfGroup): the same pixels as traceBlock on each block. Returns their hits.
  /// A group none of whose rays may reach a node holding an iso-value (its RayBundle) is
  /// written as background without its rays being made.
  int traceGroup(int gx, int gy, int x1, int y1, Buffers* b, TraversalCounters& counters) const
  {
    const int xEnd = std::min(gx + GroupSide, x1), yEnd = std::min(gy + GroupSide, y1);
    if (cullGroups_ && !groupMayHit(gx, gy, xEnd, yEnd, counters))
    {
      // No ray of the group can reach a node holding an iso-value: its pixels show the background.
      for (int y = gy; y < yEnd; ++y)
      {
        fillBackground(image_, std::size_t(y) * image_.width + gx, std::size_t(xEnd - gx), background_);
      }
      return 0;
    }
    PacketRays* rays[MaxGroupPackets] = {};
    Hit* packetHits[MaxGroupPackets] = {};
    std::optional<Compositing> compositing[MaxGroupPackets];
    Compositing* goOn[MaxGroupPackets] = {};
    std::uint64_t found[MaxGroupPackets] = {};
    int count = 0;
    for (int by = gy; by < std::min(gy + GroupSide, y1); by += PacketSide)
    {
      for (int bx = gx; bx < std::min(gx + GroupSide, x1); bx += PacketSide, ++count)
      {
        placeRays(bx, by, x1, y1, PacketSide, b[count], counters);
        rays[count] = &b[count].packet;
        packetHits[count] = b[count].packetHits;
        goOn[count] = &compositing[count].emplace(Compositing{ *this, b[count] });
      }
    }
    findFirstHitsOfGroup(typed_, cells_, rays, count, query_, counters, packetHits, goOn, found);
    int hits = 0;
    for (int n = 0; n < count; ++n)
    {
      hits += writePixels(b[n], found[n], counters);
    }
    return hits;
  }

  /// The first crossing `render` finds along the world ray of `pixel` (opaque depth, clip
  /// planes, placement and crop boxes applied as placeRays applies them); not found when the
  /// scene leaves nothing of the ray. With the world gradient there (as shading takes it).
  Hit firstHitAlong(const Ray& world, std::size_t pixel, glm::dvec3& gradient, TraversalCounters& counters) const
  {
    Ray placed = world;
    if (embedded_ && !placeRay(world, pixel, scene_, placed))
    {
      return noHit_;
    }
    const Hit hit = traceFrom(placed, counters);
    if (hit.found)
    {
      double corners[8], g[3];
      typed_.loadCorners(hit.cell[0], hit.cell[1], hit.cell[2], corners);
      worldGradientOf(corners, hit.local.x, hit.local.y, hit.local.z, g);
      gradient = glm::dvec3(g[0], g[1], g[2]);
    }
    return hit;
  }

private:
  /// Whether a ray of the pixels [x0, x1) x [y0, y1) may reach a leaf holding an iso-value
  /// (RayBundle.h: never false when one does).
  bool groupMayHit(int x0, int y0, int x1, int y1, TraversalCounters& counters) const
  {
    const int xs[4] = { x0, x1 - 1, x1 - 1, x0 }, ys[4] = { y0, y0, y1 - 1, y1 - 1 };
    IndexRay corners[4];
    for (int k = 0; k < 4; ++k)
    {
      Ray corner = rays_.ray(xs[k], ys[k]);
      if (scene_.worldToVolume)
      {
        placeInVolume(corner, *scene_.worldToVolume); // as placeRay places the rays
      }
      corners[k] = IndexRay(corner, volume_.origin, inverseSpacing_);
    }
    return bundleMayHit(query_, RayBundle(corners, rays_.parallel()), counters);
  }

  /// The rays of the block of pixels from (bx, by), `side` wide, cut at x1, y1: generated, all
  /// at once in lanes, and placed; the packet in index space (in lanes too when nothing places
  /// them). Rays of crop boxes are traced here, one by one.
  void placeRays(int bx, int by, int x1, int y1, int side, Buffers& b, TraversalCounters& counters) const
  {
    const bool embedded = embedded_, cropped = !cropCells_.empty();
    b.width = std::min(bx + side, x1) - bx;
    b.height = std::min(by + side, y1) - by;
    b.firstPixel = std::size_t(by) * image_.width + bx;
    const int count = b.width * b.height;
    rays_.blockOfRays(bx, by, b.width, b.height, b.world);
    forEachBlockPixel(
      b.width, b.height, [&](int n, int i, int j) { b.pixels[n] = std::size_t(by + j) * image_.width + bx + i; });
    b.composited = 0;
    if (!embedded && !cropped)
    {
      b.packet.assign(b.world, count, volume_.origin, inverseSpacing_);
      for (int n = 0; n < count; ++n)
      {
        b.hitOf[n] = &b.packetHits[n];
        b.packetPixel[n] = n;
      }
      return;
    }
    b.packet.count = 0;
    for (int n = 0; n < count; ++n)
    {
      b.hitOf[n] = &noHit_;
      const Ray world = b.world.ray(n);
      Ray& placed = b.placedRays[n];
      placed = world;
      if (embedded && !placeRay(world, b.pixels[n], scene_, placed))
      {
        continue; // nothing of this ray is left to trace
      }
      if (cropped)
      {
        b.croppedHits[n] = traceFrom(placed, counters);
        b.hitOf[n] = &b.croppedHits[n];
        continue;
      }
      b.hitOf[n] = &b.packetHits[b.packet.count];
      b.packetPixel[b.packet.count] = n;
      b.packet.add(IndexRay(placed, volume_.origin, inverseSpacing_));
    }
  }

  /// What the packet traversal does with each crossing of a block's rays: composited front to
  /// back as they are found; a ray goes on behind a translucent surface. An opaque first
  /// crossing ends its ray; it is shaded in writePixels with the block's others, several at a time.
  struct Compositing
  {
    const FrameTracer& tracer;
    Buffers& b;
    bool operator()(int r, const Hit& hit, double& tMin) const
    {
      const int n = b.packetPixel[r];
      if (!(b.composited >> n & 1) && !(tracer.settings_.surfaces[hit.isoIndex].opacity < 1.0))
      {
        return false;
      }
      tMin = tracer.onwardFrom(hit.t);
      return tracer.composite(b, n, b.world.ray(n), hit);
    }
  };

  /// The pixels of a block whose packet was traced (`tracedHits`: its rays that hit): the rays of
  /// crop boxes go on behind their crossings; then the block as background first, then those
  /// with a surface: the opaque first hits as they are shaded, the composited ones one by one.
  /// Returns the block's hits.
  int writePixels(Buffers& b, std::uint64_t tracedHits, TraversalCounters& counters) const
  {
    const bool embedded = embedded_, cropped = !cropCells_.empty();
    const int count = b.width * b.height;
    // The pixels whose traced ray hit (bit n: pixel n); placed rays are packet ray r for pixel
    // packetPixel[r] (rays of crop boxes are not in the packet).
    std::uint64_t hitPixels = tracedHits;
    if (embedded)
    {
      hitPixels = 0;
      for (std::uint64_t m = tracedHits; m; m &= m - 1)
      {
        hitPixels |= std::uint64_t(1) << b.packetPixel[__builtin_ctzll(m)];
      }
    }
    if (cropped)
    {
      for (int n = 0; n < count; ++n)
      {
        const Ray worldRay = b.world.ray(n);
        Ray from = b.placedRays[n];
        for (Hit hit = *b.hitOf[n]; hit.found && composite(b, n, worldRay, hit);)
        {
          from.tMin = onwardFrom(hit.t);
          hit = from.tMin <= from.tMax ? traceFrom(from, counters) : Hit{};
        }
      }
    }
    for (int j = 0; j < b.height; ++j)
    {
      fillBackground(image_, b.firstPixel + std::size_t(j) * image_.width, std::size_t(b.width), background_);
    }
    shadeFirstHits(b, hitPixels & ~b.composited);
    for (std::uint64_t m = b.composited; m; m &= m - 1)
    {
      const int n = __builtin_ctzll(m);
      writeComposited(b.pixels[n], b.world.ray(n), *b.hitOf[n], b.acc[n]);
    }
    return __builtin_popcountll(hitPixels | b.composited); // a ray of a crop box composites each crossing
  }
  using Accumulated = typename Buffers::Accumulated;

  static std::vector<double> isoValuesOf(const RenderSettings& settings)
  {
    std::vector<double> values;
    for (const IsoSurface& s : settings.surfaces)
    {
      values.push_back(s.value);
    }
    return values;
  }

  /// The first hit along a placed ray from its tMin on: in the visible crop boxes, or the whole volume.
  Hit traceFrom(const Ray& placed, TraversalCounters& counters) const
  {
    if (cropCells_.empty())
    {
      return findFirstHit(typed_, cells_, IndexRay(placed, volume_.origin, inverseSpacing_), query_, counters);
    }
    Hit nearest;
    for (const auto& crop : cropCells_)
    {
      IndexRay ray(placed, volume_.origin, inverseSpacing_);
      if (clipToBox(ray, crop.first, crop.second, ray.tMin, ray.tMax))
      {
        const Hit candidate = findFirstHit(typed_, cells_, ray, query_, counters);
        if (candidate.found && candidate.t < nearest.t)
        {
          nearest = candidate;
        }
      }
    }
    return nearest;
  }

  glm::dvec3 shade(const Ray& worldRay, const Hit& hit) const
  {
    double corners[8], gradient[3];
    typed_.loadCorners(hit.cell[0], hit.cell[1], hit.cell[2], corners);
    worldGradientOf(corners, hit.local.x, hit.local.y, hit.local.z, gradient);
    return shadeHit(glm::dvec3(gradient[0], gradient[1], gradient[2]), worldRay.direction,
      settings_.surfaces[hit.isoIndex].color, settings_.shading, worldRay.origin + hit.t * worldRay.direction);
  }

  /// The world gradient at local (u, v, w) of a cell with corners c, for one hit (V = double) or
  /// lanes of hits: the trilinear gradient times the inverse spacing (a product, not a
  /// division), then the normal matrix (glm's matrix-vector product, term by term).
  template<class V>
  __attribute__((always_inline)) void worldGradientOf(const V c[8], V u, V v, V w, V gradient[3]) const
  {
    trilinearGradientOf(c, u, v, w, gradient);
    for (int a = 0; a < 3; ++a)
    {
      gradient[a] = gradient[a] * inverseSpacing_[a];
    }
    if (normalMatrix_)
    {
      const glm::dmat3& m = *normalMatrix_;
      const V g[3] = { gradient[0], gradient[1], gradient[2] };
      for (int a = 0; a < 3; ++a)
      {
        gradient[a] = m[0][a] * g[0] + m[1][a] * g[1] + m[2][a] * g[2];
      }
    }
  }

  /// Adds a crossing to pixel n of the block; true while the ray must go on (translucent
  /// surface, not yet saturated).
  bool composite(Buffers& b, int n, const Ray& worldRay, const Hit& hit) const
  {
    Accumulated& acc = b.acc[n];
    if (!(b.composited >> n & 1))
    {
      acc = Accumulated{ glm::dvec3(0.0), 0.0 };
      b.composited |= std::uint64_t(1) << n;
    }
    const double opacity = settings_.surfaces[hit.isoIndex].opacity;
    acc.color += (1.0 - acc.alpha) * opacity * shade(worldRay, hit);
    acc.alpha += (1.0 - acc.alpha) * opacity;
    return opacity < 1.0 && acc.alpha < 0.99;
  }

  /// Shades the opaque first crossings the traversal left (the block's hits whose ray has
  /// nothing composited yet), as shade() does, L::count at a time, and writes their pixels as
  /// writeComposited writes a pixel composited from that one crossing. `pixels`: theirs (bit n:
  /// pixel n).
  template<class L>
  __attribute__((always_inline)) void shadeFirstHitsIn(Buffers& b, std::uint64_t pixels) const
  {
    using Values = typename L::Values;
    using Bytes = typename L::Ints;
    constexpr int lanes = L::count;
    int waiting[MaxPacketRays + lanes], n = 0;
    for (; pixels; pixels &= pixels - 1)
    {
      waiting[n++] = __builtin_ctzll(pixels);
    }
    if (n == 0)
    {
      return;
    }
    // The last group's lanes past the last hit repeat it.
    std::fill(waiting + n, waiting + n + lanes - 1, waiting[n - 1]);
    // One surface: its colour and opacity in every lane. The hit points only where they are used.
    const bool oneSurface = settings_.surfaces.size() == 1;
    // Two passes, each with a shorter chain of dependent operations per group of lanes, so that
    // groups overlap: the gathered corners' world gradients; then the shading and pixels.
    alignas(32) double gradients[3][MaxPacketRays + lanes];
    for (int i = 0; i < n; i += lanes)
    {
      // Each lane's hit and its cell's corners, built into lanes in registers.
      const int* of = &waiting[i];
      double corners[lanes][8];
      for (int lane = 0; lane < lanes; ++lane)
      {
        const Hit& hit = *b.hitOf[of[lane]];
        typed_.loadCorners(hit.cell[0], hit.cell[1], hit.cell[2], corners[lane]);
      }
      Values c[8], local[3], gradient[3];
      for (int k = 0; k < 8; ++k)
      {
        c[k] = lanesFrom<L>([&](int lane) { return corners[lane][k]; });
      }
      for (int a = 0; a < 3; ++a)
      {
        local[a] = lanesFrom<L>([&](int lane) { return b.hitOf[of[lane]]->local[a]; });
      }
      worldGradientOf(c, local[0], local[1], local[2], gradient);
      for (int a = 0; a < 3; ++a)
      {
        std::memcpy(&gradients[a][i], &gradient[a], sizeof gradient[a]);
      }
    }
    for (int i = 0; i < n; i += lanes)
    {
      const int* of = &waiting[i];
      const Hit* hits[lanes];
      for (int lane = 0; lane < lanes; ++lane)
      {
        hits[lane] = b.hitOf[of[lane]];
      }
      Values gradient[3], rays[3], points[3] = {}, colors[3], shaded[3];
      for (int a = 0; a < 3; ++a)
      {
        gradient[a] = lanesAt<L>(&gradients[a][i]);
        rays[a] = lanesFrom<L>([&](int lane) { return b.world.direction[a][of[lane]]; });
        colors[a] = oneSurface
          ? splat<Values>(settings_.surfaces[0].color[a])
          : lanesFrom<L>([&](int lane) { return settings_.surfaces[hits[lane]->isoIndex].color[a]; });
      }
      if (hitPointsShaded_)
      {
        const Values t = lanesFrom<L>([&](int lane) { return hits[lane]->t; });
        for (int a = 0; a < 3; ++a)
        {
          points[a] = lanesFrom<L>([&](int lane) { return b.world.origin[a][of[lane]]; }) + t * rays[a];
        }
      }
      shadeOf<Values, L>(gradient, rays, colors, settings_.shading, points, shaded);
      // The colour over the background and the alpha of the one crossing (composite(): its
      // opacity, here 1), as bytes; the window depths of the hit points.
      const Values opacities = oneSurface
        ? splat<Values>(settings_.surfaces[0].opacity)
        : lanesFrom<L>([&](int lane) { return settings_.surfaces[hits[lane]->isoIndex].opacity; });
      Bytes bytes[4];
      for (int a = 0; a < 3; ++a)
      {
        const Values over = opacities * shaded[a] + (1.0 - opacities) * settings_.background[a];
        bytes[a] = __builtin_convertvector(byteValueOf(over), Bytes);
      }
      bytes[3] = __builtin_convertvector(byteValueOf(opacities), Bytes);
      Values windowDepths{};
      if (worldToClip_)
      {
        windowDepths = windowDepthIn(*worldToClip_, points);
      }
      for (int lane = 0; lane < std::min(lanes, n - i); ++lane)
      {
        const std::size_t pixel = b.pixels[of[lane]];
        for (int a = 0; a < 4; ++a)
        {
          image_.rgba[4 * pixel + a] = std::uint8_t(bytes[a][lane]);
        }
        image_.depth[pixel] = float(hits[lane]->t);
        image_.surface[pixel] = std::int8_t(hits[lane]->isoIndex);
        if (worldToClip_)
        {
          image_.windowDepth[pixel] = float(windowDepths[lane]);
        }
      }
    }
  }
#if defined(__x86_64__) && defined(__GNUC__)
  __attribute__((target("avx2"))) void shadeFirstHitsAvx2(Buffers& b, std::uint64_t pixels) const
  {
    shadeFirstHitsIn<Lanes4Avx>(b, pixels);
  }
#endif
  void shadeFirstHits(Buffers& b, std::uint64_t pixels) const
  {
#if defined(__x86_64__) && defined(__GNUC__)
    if (hasAvx2())
    {
      shadeFirstHitsAvx2(b, pixels);
      return;
    }
#endif
    shadeFirstHitsIn<Lanes2>(b, pixels);
  }

  /// Where the ray goes on after a crossing at t.
  double onwardFrom(double t) const
  {
    return t + std::max(stepPast_, 1e-15 * t);
  }

  /// Writes colour (over the background), depth and surface of a pixel whose crossings were
  /// composited (first: its first crossing).
  void writeComposited(std::size_t pixel, const Ray& worldRay, const Hit& first, const Accumulated& acc) const
  {
    std::uint8_t* p = &image_.rgba[4 * pixel];
    const glm::dvec3 color = acc.color + (1.0 - acc.alpha) * settings_.background;
    image_.depth[pixel] = float(first.t);
    image_.surface[pixel] = std::int8_t(first.isoIndex);
    if (worldToClip_)
    {
      image_.windowDepth[pixel] = float(windowDepthOf(*worldToClip_, worldRay.origin + first.t * worldRay.direction));
    }
    p[0] = toByte(color.r);
    p[1] = toByte(color.g);
    p[2] = toByte(color.b);
    p[3] = toByte(acc.alpha);
  }

  const VolumeView& volume_;
  const TypedVolume<T> typed_;
  const CellBox cells_;
  const RayGenerator& rays_;
  const RenderSettings& settings_;
  const SceneEmbedding& scene_;
  RenderedImage& image_;
  HitQuery query_;
  const glm::dvec3 inverseSpacing_;
  const bool embedded_;
  const std::array<std::uint8_t, 4> background_;
  const double stepPast_;
  std::vector<std::pair<glm::dvec3, glm::dvec3>> cropCells_;
  std::optional<glm::dmat4> worldToClip_;
  std::optional<glm::dmat3> normalMatrix_; ///< gradients from volume to world (with worldToVolume)
  const Hit noHit_{};                      ///< the hit of a ray with nothing left to trace
  bool cullGroups_ = false;                ///< whether traceGroup culls a group as a RayBundle first
  bool hitPointsShaded_ = false;           ///< whether shading needs the hit points (window depth, positional light)
};
} // namespace
} // namespace isokd::detail
