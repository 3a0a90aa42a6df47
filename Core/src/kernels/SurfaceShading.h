// Shading of a frame's hits: the world gradient of the trilinear field at a hit and its
// Blinn–Phong colour (Shade.h), several hits in the lanes of a vector: the opaque first hits
// of a block (`shadeFirstHits`, which also writes their pixels) and the translucent layers of
// a thread's pixels, gathered as they are found (`shadeLayers`). Each lane takes the
// operations of shadeHit in its order, so a colour is the same to the last bit at any width.
#pragma once

#include "kernels/KernelIsa.h"

#include "kernels/CellIntersection.h"
#include "kernels/FrameSettings.h"
#include "kernels/Occlusion.h"
#include "kernels/PixelWriting.h"
#include "kernels/Shade.h"

#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>

namespace isokd::detail
{
inline namespace ISOKD_KERNEL_ISA
{

/// What reaches a hit (HitVisibility of Shade.h, for one hit): its lights, then its open
/// ambient fraction at [MaxShadowLights].
using HitLightFractions = double[MaxShadowLights + 1];

/// The first hits of a block's pixels: pixel n's hit is *hitOf[n], its place in the image
/// pixels[n] and its world ray the n-th of `world`; `visibility`: room for what reaches each
/// (used with shadows or ambient occlusion).
struct BlockHits
{
  const Hit* const* hitOf;
  const std::size_t* pixels;
  const RaysByComponent& world;
  HitLightFractions* visibility;
};

/// A crossing of a translucent layer (or the opaque one behind such layers) waiting to be
/// shaded: its hit along the world ray of its pixel (ray n of `world`), and the weight its
/// colour gets in the pixel's sum `color` (front to back: (1 - alpha) * opacity, alpha that of
/// the layers in front).
struct Layer
{
  Hit hit;
  const RaysByComponent* world;
  int n;
  std::size_t pixel;
  double weight;
  glm::dvec3* color;
};

/// Lane k's hit, its world ray and, with shadows or ambient occlusion, what reaches it: what
/// the lanes' shading reads of the hits it shades.
template<class L>
struct HitsInLanes
{
  const Hit* hit[L::count];
  typename L::Values origin[3], direction[3];
  const HitLightFractions* visibility[L::count];
};

template<class T>
class SurfaceShading
{
public:
  /// `worldToClip`: the image's projection when window depths are written, else null;
  /// `occlusion`: the secondary rays for shadows and ambient occlusion, null without them.
  SurfaceShading(const VolumeView& volume, const RenderSettings& settings, const glm::dmat4* worldToClip,
    const OcclusionTracer<T>* occlusion)
    : typed_(volume)
    , occlusion_(occlusion)
    , settings_(settings)
    , inverseSpacing_(1.0 / volume.spacing)
    , worldToClip_(worldToClip)
    , hitPointsShaded_(worldToClip ||
        std::any_of(settings.shading.lights.begin(), settings.shading.lights.end(),
          [](const Light& light) { return light.positional; }))
  {
    if (settings.scene.worldToVolume)
    {
      // Normals map with the inverse transpose of volume -> world, i.e. M^T for M = world -> volume.
      normalMatrix_ = glm::transpose(glm::dmat3(*settings.scene.worldToVolume));
    }
  }

  /// The world gradient of the field at a hit.
  glm::dvec3 gradientAt(const Hit& hit) const
  {
    double corners[8], gradient[3];
    typed_.loadCorners(hit.cell[0], hit.cell[1], hit.cell[2], corners);
    worldGradientOf(corners, hit.local.x, hit.local.y, hit.local.z, gradient);
    return { gradient[0], gradient[1], gradient[2] };
  }

  /// Shades the opaque first crossings of the block's pixels `pixels` (bit n: pixel n) and
  /// writes those pixels as writeComposited writes a pixel composited from that one crossing,
  /// WideLanes::count at a time.
  void shadeFirstHits(
    const BlockHits& block, std::uint64_t pixels, RenderedImage& image, TraversalCounters& counters) const
  {
    if (occlusion_)
    {
      // What reaches each hit, by its secondary rays (one at a time), before the lanes shade them.
      for (std::uint64_t m = pixels; m; m &= m - 1)
      {
        const int n = __builtin_ctzll(m);
        const Hit& hit = *block.hitOf[n];
        visibilityOf(block.world.ray(n), hit, gradientAt(hit), block.pixels[n], block.visibility[n], counters);
      }
    }
    shadeFirstHitsIn<WideLanes>(block, pixels, image);
  }

  /// Shades `count` layers and adds each one's weighted colour to its pixel's sum, in their
  /// order (a pixel's layers front to back), WideLanes::count at a time; `visibility`: room for
  /// what reaches each (with shadows or ambient occlusion).
  void shadeLayers(const Layer* layers, int count, HitLightFractions* visibility, TraversalCounters& counters) const
  {
    if (count == 0)
    {
      return;
    }
    if (occlusion_)
    {
      for (int k = 0; k < count; ++k)
      {
        const Layer& layer = layers[k];
        visibilityOf(layer.world->ray(layer.n), layer.hit, gradientAt(layer.hit), layer.pixel, visibility[k], counters);
      }
    }
    shadeLayersIn<WideLanes>(layers, count, visibility);
  }

private:
  /// What reaches a hit along `worldRay` with world gradient `gradient` (OcclusionTracer).
  void visibilityOf(const Ray& worldRay, const Hit& hit, const glm::dvec3& gradient, std::size_t pixel,
    HitLightFractions& reaching, TraversalCounters& counters) const
  {
    // The unit normal as shadeOf takes it: the gradient normalised, turned towards the viewer.
    const double length = glm::length(gradient);
    glm::dvec3 normal = gradient / length;
    normal = glm::dot(normal, -worldRay.direction) < 0.0 ? -normal : normal;
    if (!(length > 0.0) || !std::isfinite(length))
    {
      normal = -worldRay.direction; // a flat spot: shaded without a light direction
    }
    occlusion_->visibilityAt(worldRay, hit, normal, pixel, reaching, reaching[MaxShadowLights], counters);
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

  /// shadeFirstHits with L::count hits at a time, in two passes, each with a shorter chain of
  /// dependent operations per group of lanes, so that groups overlap: the gathered corners'
  /// world gradients; then the shading and the pixels.
  template<class L>
  __attribute__((always_inline)) void shadeFirstHitsIn(
    const BlockHits& block, std::uint64_t pixels, RenderedImage& image) const
  {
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
    alignas(32) double gradients[3][MaxPacketRays + lanes];
    for (int i = 0; i < n; i += lanes)
    {
      const Hit* hits[lanes];
      for (int lane = 0; lane < lanes; ++lane)
      {
        hits[lane] = block.hitOf[waiting[i + lane]];
      }
      gradientsIn<L>(hits, &gradients[0][i], &gradients[1][i], &gradients[2][i]);
    }
    for (int i = 0; i < n; i += lanes)
    {
      const double* g[3] = { &gradients[0][i], &gradients[1][i], &gradients[2][i] };
      shadeAndWriteIn<L>(block, &waiting[i], std::min(lanes, n - i), g, image);
    }
  }

  /// shadeLayers with L::count layers at a time, in shadeFirstHitsIn's two passes, a chunk
  /// of layers at a time.
  template<class L>
  __attribute__((always_inline)) void shadeLayersIn(
    const Layer* layers, int count, const HitLightFractions* visibility) const
  {
    using Values = typename L::Values;
    constexpr int lanes = L::count, chunk = 8 * lanes;
    alignas(32) double gradients[3][chunk];
    for (int first = 0; first < count; first += chunk)
    {
      const int n = std::min(chunk, count - first);
      HitsInLanes<L> in[chunk / lanes];
      for (int i = 0; i < n; i += lanes)
      {
        // The last group's lanes past the last layer repeat it.
        const auto layerOf = [&](int lane) { return first + std::min(i + lane, n - 1); };
        HitsInLanes<L>& group = in[i / lanes];
        for (int lane = 0; lane < lanes; ++lane)
        {
          group.hit[lane] = &layers[layerOf(lane)].hit;
          group.visibility[lane] = &visibility[layerOf(lane)];
        }
        for (int a = 0; a < 3; ++a)
        {
          const auto layer = [&](int lane) -> const Layer& { return layers[layerOf(lane)]; };
          group.direction[a] = lanesFrom<L>([&](int lane) { return layer(lane).world->direction[a][layer(lane).n]; });
          if (hitPointsShaded_)
          {
            group.origin[a] = lanesFrom<L>([&](int lane) { return layer(lane).world->origin[a][layer(lane).n]; });
          }
        }
        gradientsIn<L>(group.hit, &gradients[0][i], &gradients[1][i], &gradients[2][i]);
      }
      for (int i = 0; i < n; i += lanes)
      {
        const double* g[3] = { &gradients[0][i], &gradients[1][i], &gradients[2][i] };
        Values shaded[3], points[3];
        shadeIn<L>(in[i / lanes], g, shaded, points);
        for (int lane = 0; lane < std::min(lanes, n - i); ++lane)
        {
          const Layer& layer = layers[first + i + lane];
          *layer.color += layer.weight * glm::dvec3(shaded[0][lane], shaded[1][lane], shaded[2][lane]);
        }
      }
    }
  }

  /// The world gradients of the hits hits[0 .. L::count) into gx, gy, gz.
  template<class L>
  __attribute__((always_inline)) void gradientsIn(
    const Hit* const hits[L::count], double* gx, double* gy, double* gz) const
  {
    using Values = typename L::Values;
    constexpr int lanes = L::count;
    // Each lane's hit and its cell's corners, built into lanes in registers.
    double corners[lanes][8];
    for (int lane = 0; lane < lanes; ++lane)
    {
      const Hit& hit = *hits[lane];
      typed_.loadCorners(hit.cell[0], hit.cell[1], hit.cell[2], corners[lane]);
    }
    Values c[8], local[3], gradient[3];
    for (int k = 0; k < 8; ++k)
    {
      c[k] = lanesFrom<L>([&](int lane) { return corners[lane][k]; });
    }
    for (int a = 0; a < 3; ++a)
    {
      local[a] = lanesFrom<L>([&](int lane) { return hits[lane]->local[a]; });
    }
    worldGradientOf(c, local[0], local[1], local[2], gradient);
    std::memcpy(gx, &gradient[0], sizeof gradient[0]);
    std::memcpy(gy, &gradient[1], sizeof gradient[1]);
    std::memcpy(gz, &gradient[2], sizeof gradient[2]);
  }

  /// The colours of the hits `in` with world gradients `gradients` into `shaded`, their world
  /// points into `points` where shading takes them (hitPointsShaded_; else 0).
  template<class L>
  __attribute__((always_inline)) void shadeIn(const HitsInLanes<L>& in, const double* const gradients[3],
    typename L::Values shaded[3], typename L::Values points[3]) const
  {
    using Values = typename L::Values;
    // One surface: its colour in every lane. The hit points only where they are used.
    const bool oneSurface = settings_.surfaces.size() == 1;
    Values gradient[3], colors[3];
    for (int a = 0; a < 3; ++a)
    {
      gradient[a] = lanesAt<L>(gradients[a]);
      colors[a] = oneSurface
        ? splat<Values>(settings_.surfaces[0].color[a])
        : lanesFrom<L>([&](int lane) { return settings_.surfaces[in.hit[lane]->isoIndex].color[a]; });
      points[a] = Values{};
    }
    if (hitPointsShaded_)
    {
      const Values t = lanesFrom<L>([&](int lane) { return in.hit[lane]->t; });
      for (int a = 0; a < 3; ++a)
      {
        points[a] = in.origin[a] + t * in.direction[a];
      }
    }
    if (occlusion_)
    {
      const int lights = occlusion_->lightCount();
      Values reaching[MaxShadowLights];
      for (int l = 0; l < lights; ++l)
      {
        reaching[l] = lanesFrom<L>([&](int lane) { return (*in.visibility[lane])[l]; });
      }
      const HitVisibility<Values> visibility{ reaching,
        lanesFrom<L>([&](int lane) { return (*in.visibility[lane])[MaxShadowLights]; }) };
      shadeOf<Values>(gradient, in.direction, colors, settings_.shading, points, shaded, &visibility);
    }
    else
    {
      shadeOf<Values>(gradient, in.direction, colors, settings_.shading, points, shaded);
    }
  }

  /// Shades the hits of pixels of[0 .. L::count) with world gradients `gradients` and writes
  /// the first `count` of those pixels.
  template<class L>
  __attribute__((always_inline)) void shadeAndWriteIn(
    const BlockHits& block, const int* of, int count, const double* const gradients[3], RenderedImage& image) const
  {
    using Values = typename L::Values;
    using Bytes = typename L::Ints;
    constexpr int lanes = L::count;
    const bool oneSurface = settings_.surfaces.size() == 1;
    HitsInLanes<L> in;
    for (int lane = 0; lane < lanes; ++lane)
    {
      in.hit[lane] = block.hitOf[of[lane]];
      in.visibility[lane] = &block.visibility[of[lane]];
    }
    for (int a = 0; a < 3; ++a)
    {
      in.direction[a] = lanesFrom<L>([&](int lane) { return block.world.direction[a][of[lane]]; });
      if (hitPointsShaded_)
      {
        in.origin[a] = lanesFrom<L>([&](int lane) { return block.world.origin[a][of[lane]]; });
      }
    }
    const Hit* const* hits = in.hit;
    Values shaded[3], points[3];
    shadeIn<L>(in, gradients, shaded, points);
    // The colour over the background and the alpha of the one crossing (addCrossing: its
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
    for (int lane = 0; lane < count; ++lane)
    {
      const std::size_t pixel = block.pixels[of[lane]];
      for (int a = 0; a < 4; ++a)
      {
        image.rgba[4 * pixel + a] = std::uint8_t(bytes[a][lane]);
      }
      image.depth[pixel] = float(hits[lane]->t);
      image.surface[pixel] = std::int8_t(hits[lane]->isoIndex);
      writeHitCell(image, pixel, *hits[lane]);
      if (worldToClip_)
      {
        image.windowDepth[pixel] = float(windowDepths[lane]);
      }
    }
  }

  const TypedVolume<T> typed_;
  const OcclusionTracer<T>* const occlusion_;
  const RenderSettings& settings_;
  const glm::dvec3 inverseSpacing_;
  const glm::dmat4* const worldToClip_;
  const bool hitPointsShaded_;             ///< whether shading needs the hit points (window depth, positional light)
  std::optional<glm::dmat3> normalMatrix_; ///< gradients from volume to world (with worldToVolume)
};

} // namespace ISOKD_KERNEL_ISA
} // namespace isokd::detail
