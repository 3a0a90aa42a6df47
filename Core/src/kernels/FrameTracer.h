// One frame of the ray caster for one scalar type (RayCaster.cxx): what a frame computes once
// (the query, the rays' placement, the shading) and the work on one block of pixels: its rays
// generated and placed, traced as one packet (or one by one), their crossings composited front
// to back (their weights as they are found, their colours shaded in lanes a batch at a time),
// the opaque first hits shaded together, the pixels written.
#pragma once

#include "kernels/KernelIsa.h"

#include "isokd/CellMaskCache.h"
#include "isokd/RayCaster.h"
#include "kernels/BlockOfRays.h"
#include "kernels/Crossings.h"
#include "kernels/PacketGroup.h"
#include "kernels/PacketTraversal.h"
#include "kernels/PixelWriting.h"
#include "kernels/RayBundle.h"
#include "kernels/RayPlacement.h"
#include "kernels/SurfaceShading.h"

#include <glm/matrix.hpp>

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <vector>

namespace isokd::detail
{
inline namespace ISOKD_KERNEL_ISA
{
// Internal linkage (this header belongs to RayCaster.cxx and Picking.cxx alone): the traversal
// instantiated for the tracer's callbacks stays local to the library and is optimised as a whole.
namespace
{
template<class T>
class FrameTracer
{
public:
  /// Pixels per edge of a pixel block, whose rays are traced as one packet.
  static constexpr int PacketSide = 8;
  static_assert(PacketSide * PacketSide <= MaxPacketRays, "a pixel block fits one packet");
  /// Pixels per edge of a group of pixel blocks (traceGroup).
  static constexpr int GroupSide = 4 * PacketSide;
  static_assert(
    (GroupSide / PacketSide) * (GroupSide / PacketSide) <= MaxGroupPackets, "a group's packets descend together");

  /// The arrays one pixel block works in, kept across the blocks a thread traces (each block
  /// writes what it reads). Its rays r = 0, 1, ... (in the packet, or traced one by one through
  /// crop boxes) belong to pixels rayPixel[r]; pixel n's first hit is *hitOf[n].
  struct Buffers
  {
    std::size_t pixels[MaxPacketRays];
    RaysByComponent world; ///< the pixels' rays in world space
    Ray placedRays[MaxPacketRays];
    Hit hits[MaxPacketRays];         ///< the traced rays' first hits, by ray
    const Hit* hitOf[MaxPacketRays]; ///< each pixel's first hit (in `hits`, or noHit_)
    PacketRays packet;               ///< the rays traced as a packet, in index space
    int rayPixel[MaxPacketRays];
    int croppedRays; ///< rays traced one by one through the crop boxes (then the packet is empty)
    Accumulated acc[MaxPacketRays];
    HitLightFractions visibility[MaxPacketRays]; ///< with shadows or ambient occlusion: what reaches each first hit
    std::uint64_t composited; ///< bit n: a crossing was added to acc[n] (an opaque first hit waits for shadeFirstHits)
    int width, height;        ///< the block's pixels
    std::size_t firstPixel;   ///< its lower left one
  };

  /// The layers found by a thread's blocks (composite) that wait to be shaded together
  /// (SurfaceShading::shadeLayers): when there is no room left, and before pixels are written.
  struct PendingLayers
  {
    static constexpr int Room = 128;
    Layer layers[Room];
    HitLightFractions visibility[Room];
    int count = 0;
  };

  /// What a thread works in, made once per thread per frame: one Buffers per block of a group,
  /// and its pending layers.
  struct Workspace
  {
    Buffers blocks[MaxGroupPackets];
    PendingLayers layers;
  };

  FrameTracer(const VolumeView& volume, const Accelerator& accelerator, const RayGenerator& rays,
    const RenderSettings& settings, RenderedImage& image)
    : typed_(volume)
    , cells_(volume.cells())
    , rays_(rays)
    , settings_(settings)
    , image_(image)
    , placement_(volume, settings.scene)
    , worldToClip_(settings.scene.clipToWorld ? std::optional(glm::inverse(*settings.scene.clipToWorld)) : std::nullopt)
    , blockMasks_(settings.coherentPackets ? cellMasksOf(volume, accelerator, settings) : nullptr)
    , query_(queryOf(accelerator, settings, blockMasks_.get()))
    , occlusion_(settings.shading.enabled && (settings.shading.shadows || settings.shading.ambientOcclusionSamples > 0)
          ? std::make_unique<OcclusionTracer<T>>(typed_, cells_, query_, placement_, settings, volume)
          : nullptr)
    , shading_(volume, settings, worldToClip_ ? &*worldToClip_ : nullptr, occlusion_.get())
    , background_(backgroundBytes(settings.background))
    , step_(volume.spacing)
  {
    // Groups of packets are culled as ray bundles against the tree first. The scene only
    // shortens the rays (opaque depth, clip planes, crop boxes) or maps them by an affine
    // placement (checkSettings refuses any other), which keeps a bundle's planes around its rays.
    cullGroups_ = bool(query_.blockMasks);
  }

  /// Traces the pixel (x, y) by its ray alone (the reference path, whose counters are the
  /// per-ray ones of Schilling 2009); returns its hits (0 or 1).
  int tracePixel(int x, int y, Workspace& w, TraversalCounters& counters) const
  {
    Buffers& b = w.blocks[0];
    placeRays(x, y, 1, 1, b);
    Compositing goOn{ *this, b, w.layers, counters };
    const std::uint64_t cropped = traceCropped(b, goOn, counters);
    const std::uint64_t found = cropped | findFirstHits(typed_, cells_, b.packet, query_, counters, b.hits, goOn);
    shadeLayers(w.layers, counters);
    return writePixels(b, found, counters);
  }

  /// Traces the pixel blocks of the group of pixels from (gx, gy), GroupSide wide, cut at x1, y1
  /// (`b`: one Buffers per block), their packets descending the tree together where they can
  /// (findFirstHitsOfGroup): the same pixels as each block traced alone. Returns their hits.
  /// A group none of whose rays may reach a node holding an iso-value (its RayBundle) is
  /// written as background without its rays being made.
  int traceGroup(int gx, int gy, int x1, int y1, Workspace& w, TraversalCounters& counters) const
  {
    Buffers* b = w.blocks;
    const int xEnd = std::min(gx + GroupSide, x1), yEnd = std::min(gy + GroupSide, y1);
    if (cullGroups_ && !groupMayHit(gx, gy, xEnd, yEnd, counters))
    {
      for (int y = gy; y < yEnd; ++y)
      {
        fillBackground(image_, std::size_t(y) * image_.width + gx, std::size_t(xEnd - gx), background_);
      }
      return 0;
    }
    std::optional<Compositing> compositing[MaxGroupPackets];
    PacketGroup<Compositing> group;
    std::uint64_t cropped[MaxGroupPackets] = {};
    for (int by = gy; by < yEnd; by += PacketSide)
    {
      for (int bx = gx; bx < xEnd; bx += PacketSide, ++group.count)
      {
        Buffers& block = b[group.count];
        placeRays(bx, by, std::min(PacketSide, xEnd - bx), std::min(PacketSide, yEnd - by), block);
        Compositing& goOn = compositing[group.count].emplace(Compositing{ *this, block, w.layers, counters });
        cropped[group.count] = traceCropped(block, goOn, counters);
        group.packets[group.count] = { &block.packet, block.hits, &goOn, 0 };
      }
    }
    findFirstHitsOfGroup(typed_, cells_, query_, counters, group);
    shadeLayers(w.layers, counters);
    int hits = 0;
    for (int n = 0; n < group.count; ++n)
    {
      hits += writePixels(b[n], cropped[n] | group.packets[n].found, counters);
    }
    return hits;
  }

  /// The first crossing `render` finds along the world ray of `pixel` (opaque depth, clip
  /// planes, placement and crop boxes applied as placeRays applies them); not found when the
  /// scene leaves nothing of the ray. With the world gradient there (as shading takes it).
  Hit firstHitAlong(const Ray& world, std::size_t pixel, glm::dvec3& gradient, TraversalCounters& counters) const
  {
    Ray placed = world;
    if (placement_.changesRays() && !placement_.place(world, pixel, placed))
    {
      return noHit_;
    }
    const Hit hit = placement_.firstHit(typed_, cells_, query_, placed, counters);
    if (hit.found)
    {
      gradient = shading_.gradientAt(hit);
    }
    return hit;
  }

private:
  /// What the traversals do with each crossing of a block's rays: composited front to back as
  /// they are found; a ray goes on behind a translucent surface. An opaque first crossing ends
  /// its ray; it is shaded in writePixels with the block's others, several at a time.
  struct Compositing
  {
    const FrameTracer& tracer;
    Buffers& b;
    PendingLayers& layers;       ///< where the crossings wait to be shaded
    TraversalCounters& counters; ///< where the crossings' secondary rays are counted
    __attribute__((always_inline)) bool operator()(int r, const Hit& hit, double& tMin) const
    {
      const int n = b.rayPixel[r];
      if (!(b.composited >> n & 1) && !(tracer.settings_.surfaces[hit.isoIndex].opacity < 1.0))
      {
        return false; // the most common case: an opaque first crossing, inlined in the traversal
      }
      tMin = tracer.step_.onwardFrom(hit.t);
      return tracer.composite(b, n, hit, layers, counters);
    }
  };

  /// Adds a crossing to pixel n of the block: its weight now, its colour once the layers
  /// pending are shaded; true while the ray must go on.
  bool composite(Buffers& b, int n, const Hit& hit, PendingLayers& pending, TraversalCounters& counters) const
  {
    if (!(b.composited >> n & 1))
    {
      b.acc[n] = Accumulated{ glm::dvec3(0.0), 0.0 };
      b.composited |= std::uint64_t(1) << n;
    }
    if (pending.count == PendingLayers::Room)
    {
      shadeLayers(pending, counters);
    }
    const double opacity = settings_.surfaces[hit.isoIndex].opacity;
    Accumulated& acc = b.acc[n];
    pending.layers[pending.count++] = Layer{ hit, &b.world, n, b.pixels[n], addCrossing(acc, opacity), &acc.color };
    return goesOnBehind(acc, opacity);
  }

  /// Shades the pending layers into their pixels' sums.
  void shadeLayers(PendingLayers& pending, TraversalCounters& counters) const
  {
    shading_.shadeLayers(pending.layers, pending.count, pending.visibility, counters);
    pending.count = 0;
  }

  /// Whether a ray of the pixels [x0, x1) x [y0, y1) may reach a leaf holding an iso-value
  /// (RayBundle.h: never false when one does).
  bool groupMayHit(int x0, int y0, int x1, int y1, TraversalCounters& counters) const
  {
    const int xs[4] = { x0, x1 - 1, x1 - 1, x0 }, ys[4] = { y0, y0, y1 - 1, y1 - 1 };
    IndexRay corners[4];
    for (int k = 0; k < 4; ++k)
    {
      corners[k] = placement_.indexRay(placement_.placedOnly(rays_.ray(xs[k], ys[k])));
    }
    return bundleMayHit(query_, RayBundle(corners, rays_.parallel()), counters);
  }

  /// The rays of the `width` x `height` pixels from (bx, by): generated, all at once in lanes,
  /// and placed; the packet in index space (in lanes too when nothing places them), or, with
  /// crop boxes, the placed rays to trace one by one.
  void placeRays(int bx, int by, int width, int height, Buffers& b) const
  {
    b.width = width;
    b.height = height;
    b.firstPixel = std::size_t(by) * image_.width + bx;
    const int count = width * height;
    rays_.blockOfRaysIn<SquareLanes>(bx, by, width, height, b.world);
    forEachBlockPixel(
      width, height, [&](int n, int i, int j) { b.pixels[n] = std::size_t(by + j) * image_.width + bx + i; });
    b.composited = 0;
    b.croppedRays = 0;
    if (!placement_.changesRays())
    {
      b.packet.assign(b.world, count, placement_.origin(), placement_.inverseSpacing());
      for (int n = 0; n < count; ++n)
      {
        b.hitOf[n] = &b.hits[n];
        b.rayPixel[n] = n;
      }
      return;
    }
    b.packet.count = 0;
    int traced = 0;
    for (int n = 0; n < count; ++n)
    {
      b.hitOf[n] = &noHit_;
      Ray& placed = b.placedRays[n];
      if (!placement_.place(b.world.ray(n), b.pixels[n], placed))
      {
        continue; // nothing of this ray is left to trace
      }
      b.hitOf[n] = &b.hits[traced];
      b.rayPixel[traced++] = n;
      if (!placement_.cropped())
      {
        b.packet.add(placement_.indexRay(placed));
      }
    }
    b.croppedRays = placement_.cropped() ? traced : 0;
  }

  /// Traces the block's rays of crop boxes one by one, each going on behind its crossings as
  /// `goOn` says; returns the rays that hit (bit r: ray r).
  std::uint64_t traceCropped(Buffers& b, Compositing& goOn, TraversalCounters& counters) const
  {
    std::uint64_t found = 0;
    for (int r = 0; r < b.croppedRays; ++r)
    {
      const auto trace = [&](const Ray& from) { return placement_.firstHit(typed_, cells_, query_, from, counters); };
      found |= std::uint64_t(traceCrossings(r, b.placedRays[b.rayPixel[r]], trace, goOn, b.hits[r])) << r;
    }
    return found;
  }

  /// The pixels of a traced block (`tracedHits`: its rays that hit): the block as background
  /// first, then those with a surface: the opaque first hits as they are shaded, the composited
  /// ones one by one. Returns the block's hits.
  int writePixels(Buffers& b, std::uint64_t tracedHits, TraversalCounters& counters) const
  {
    std::uint64_t hitPixels = tracedHits; // bit n: pixel n's ray hit (ray r is pixel r's unless placed)
    if (placement_.changesRays())
    {
      hitPixels = 0;
      for (std::uint64_t m = tracedHits; m; m &= m - 1)
      {
        hitPixels |= std::uint64_t(1) << b.rayPixel[__builtin_ctzll(m)];
      }
    }
    for (int j = 0; j < b.height; ++j)
    {
      fillBackground(image_, b.firstPixel + std::size_t(j) * image_.width, std::size_t(b.width), background_);
    }
    shading_.shadeFirstHits(
      BlockHits{ b.hitOf, b.pixels, b.world, b.visibility }, hitPixels & ~b.composited, image_, counters);
    const glm::dmat4* worldToClip = worldToClip_ ? &*worldToClip_ : nullptr;
    for (std::uint64_t m = b.composited; m; m &= m - 1)
    {
      const int n = __builtin_ctzll(m);
      writeComposited(image_, b.pixels[n], b.world.ray(n), *b.hitOf[n], b.acc[n], settings_.background, worldToClip);
    }
    return __builtin_popcountll(hitPixels);
  }

  static std::vector<double> isoValuesOf(const RenderSettings& settings)
  {
    std::vector<double> values;
    for (const IsoSurface& s : settings.surfaces)
    {
      values.push_back(s.value);
    }
    return values;
  }

  /// The cell masks of the packets' block walk: the accelerator's cached ones, else the frame's
  /// own (filled as blocks are met); none without the kD-tree.
  static std::shared_ptr<CellBlockMasks> cellMasksOf(
    const VolumeView& volume, const Accelerator& accelerator, const RenderSettings& settings)
  {
    if (accelerator.acceleration != Acceleration::KdTree || !accelerator.tree)
    {
      return nullptr;
    }
    return accelerator.cellMasks
      ? accelerator.cellMasks->masksFor(*accelerator.tree, volume.scalars, isoValuesOf(settings))
      : std::make_shared<CellBlockMasks>(accelerator.tree->rootBox());
  }

  /// The frame's query, with the cell masks `masks` (null: none).
  static HitQuery queryOf(const Accelerator& accelerator, const RenderSettings& settings, CellBlockMasks* masks)
  {
    HitQuery query(accelerator, settings.method, isoValuesOf(settings));
    query.blockMasks = masks;
    return query;
  }

  const TypedVolume<T> typed_;
  const CellBox cells_;
  const RayGenerator& rays_;
  const RenderSettings& settings_;
  RenderedImage& image_;
  const RayPlacement placement_;
  const std::optional<glm::dmat4> worldToClip_;
  const std::shared_ptr<CellBlockMasks> blockMasks_; ///< the query's (packets only), held for the frame
  const HitQuery query_;
  const std::unique_ptr<const OcclusionTracer<T>> occlusion_; ///< with shadows or ambient occlusion
  const SurfaceShading<T> shading_;
  const std::array<std::uint8_t, 4> background_;
  const CrossingStep step_;
  const Hit noHit_{};       ///< the hit of a ray with nothing left to trace
  bool cullGroups_ = false; ///< whether traceGroup culls a group as a RayBundle first
};
} // namespace
} // namespace ISOKD_KERNEL_ISA
} // namespace isokd::detail
