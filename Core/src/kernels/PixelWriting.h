// What a frame writes per pixel: the colour bytes (over the background), the ray distance, the
// surface index and, under a projection, the window depth; and the pixels that show no surface.
#pragma once

#include "kernels/KernelIsa.h"

#include "isokd/RayCaster.h"
#include "kernels/Lanes.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

namespace isokd::detail
{
inline namespace ISOKD_KERNEL_ISA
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
  if (!image.hitCell.empty())
  {
    std::fill_n(&image.hitCell[pixel], count, CellIndex{ -1, -1, -1 });
    std::fill_n(&image.nearestPoint[pixel], count, CellIndex{ -1, -1, -1 });
  }
}
/// Records the cell of a pixel's first crossing and the grid point nearest it, where the image
/// keeps them (RenderSettings::recordHitCells).
inline void writeHitCell(RenderedImage& image, std::size_t pixel, const Hit& first)
{
  if (!image.hitCell.empty())
  {
    image.hitCell[pixel] = first.cell;
    image.nearestPoint[pixel] = nearestGridPoint(first);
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

/// The crossings of one pixel's ray added up front to back (Compositing.h).
struct Accumulated
{
  glm::dvec3 color;
  double alpha;
};

/// Writes a pixel whose crossings were composited into `acc`: its colour over the background,
/// the depth and surface of its first crossing `first` along `worldRay`, and that crossing's
/// window depth under `worldToClip` (when given).
inline void writeComposited(RenderedImage& image, std::size_t pixel, const Ray& worldRay, const Hit& first,
  const Accumulated& acc, const glm::dvec3& background, const glm::dmat4* worldToClip)
{
  std::uint8_t* p = &image.rgba[4 * pixel];
  const glm::dvec3 color = acc.color + (1.0 - acc.alpha) * background;
  image.depth[pixel] = float(first.t);
  image.surface[pixel] = std::int8_t(first.isoIndex);
  writeHitCell(image, pixel, first);
  if (worldToClip)
  {
    image.windowDepth[pixel] = float(windowDepthOf(*worldToClip, worldRay.origin + first.t * worldRay.direction));
  }
  p[0] = toByte(color.r);
  p[1] = toByte(color.g);
  p[2] = toByte(color.b);
  p[3] = toByte(acc.alpha);
}
} // namespace ISOKD_KERNEL_ISA
} // namespace isokd::detail
