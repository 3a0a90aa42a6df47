// What vtkIsoRayCastMapper draws during a hardware selection pass (vtkHardwareSelector, which
// ParaView's cell and point selection, hover and ConvertDisplayToPointOnSurface read): per
// pixel that shows a surface, the pass's 24-bit value as RGB bytes instead of its colour: the
// prop's colour value (actor, process and composite passes), or the picked cell's id or the id
// of the grid point nearest the hit, its low or high 24 bits (whether a pixel holds a prop at
// all is the actor pass's to say).
//
// The ids are those of the ray through the pixel's lower-left corner, display point (x, y):
// that is the ray VTK's DisplayToWorld gives for (x, y), which ParaView intersects with the
// selected cell to find its point on the surface (vtkPVRayCastPickingHelper). The ray through
// the pixel's centre (the picture's) can meet another cell, which that ray may then miss.
// Not wrapped.
#pragma once

#include "isokd/RayCaster.h"

#include <glm/mat4x4.hpp>

class vtkHardwareSelector;

namespace isokd::vtk
{
/// `clipToWorld` with its rays moved from the pixel centres to their lower-left corners, for an
/// image of width x height pixels across the projection.
glm::dmat4 throughPixelCorners(const glm::dmat4& clipToWorld, int width, int height);

/// Replaces the colours of `centres` (the frame as drawn) by the current pass's ids, taken
/// from `corners` (the same frame through throughPixelCorners, with
/// RenderSettings::recordHitCells) of a volume of `dimensions` points: alpha 255 where both
/// rays of a pixel hit a surface (opaque, whatever its opacity: the first crossing is picked),
/// 0 elsewhere; the drawn depth stays the picture's. Tells the selector the largest point and
/// cell ids, which decide whether the high-24-bit passes run.
void writeSelectionIds(vtkHardwareSelector* selector, const std::array<int, 3>& dimensions,
  const RenderedImage& corners, RenderedImage& centres);
} // namespace isokd::vtk
