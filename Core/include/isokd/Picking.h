// Picking: the exact first crossing that render() shows at a point of the image, with what a
// caller needs to place something on the surface (world point, distance, surface, cell,
// gradient, normal).
#pragma once

#include "isokd/RayCaster.h"

namespace isokd
{

struct PickedPoint
{
  bool hit = false;
  glm::dvec3 position{ 0.0 }; ///< world point of the crossing
  double distance = Infinity; ///< along the unit world ray from its origin: render()'s depth there
  int surface = -1;           ///< index into RenderSettings::surfaces
  CellIndex cell{ 0, 0, 0 };  ///< the cell (i, j, k) it lies in
  glm::dvec3 gradient{ 0.0 }; ///< of the trilinear field there, in world coordinates
  glm::dvec3 normal{ 0.0 };   ///< the unit gradient turned towards the viewer; 0 where it has no direction
  Ray ray;                    ///< the world ray through the point
};

/// The first crossing of any iso-surface along the ray through image point (x, y) of the frame
/// `render(volume, accelerator, camera, settings)` would draw (pixel (i, j)'s centre at
/// (i + 0.5, j + 0.5), y up; any point of [0, width] x [0, height]): the same ray at pixel
/// centres, the same clipping, cropping, placement, opaque depth (that of the pixel holding
/// the point), traced region and tie rule, so at a centre `distance` is the render's depth to
/// the last bit. A translucent surface is picked where its first crossing is. Throws
/// InvalidInput for what render() refuses and for a point outside the image or not finite.
PickedPoint pickFirstHit(const VolumeView& volume, const Accelerator& accelerator, const Camera& camera,
  const RenderSettings& settings, double x, double y);

} // namespace isokd
