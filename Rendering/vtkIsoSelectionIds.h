// What vtkIsoRayCastMapper draws during a hardware selection pass (vtkHardwareSelector, which
// ParaView's cell and point selection, hover and ConvertDisplayToPointOnSurface read): per
// pixel that shows a surface, the pass's 24-bit value as RGB bytes instead of its colour: the
// prop's colour value (actor, process and composite passes), or the picked cell's id or the id
// of the grid point nearest the hit, its low or high 24 bits (whether a pixel holds a prop at all
// is the actor pass's to say).
// Not wrapped.
#pragma once

#include "isokd/RayCaster.h"

class vtkHardwareSelector;

namespace isokd::vtk
{
/// Replaces the colours of `image` (a frame with RenderSettings::recordHitCells, of a volume of
/// `dimensions` points) by the current pass's ids: alpha 255 where a surface was hit (opaque,
/// whatever its opacity: the first crossing is picked), 0 elsewhere. Tells the selector the
/// largest point and cell ids, which decide whether the high-24-bit passes run.
void writeSelectionIds(vtkHardwareSelector* selector, const std::array<int, 3>& dimensions, RenderedImage& image);
} // namespace isokd::vtk
