// A slow, independent reference for the first hit, used to verify every fast path:
//  - cells are enumerated from the sorted list of all grid-plane crossings along the ray
//    (no DDA state), and
//  - inside a cell whose corner range holds the iso-value, the first root of the trilinear
//    field along the ray is found by branch and bound: a sub-segment is discarded when the
//    trilinear values at the corners of its bounding box (exact bounds of a trilinear
//    function over a box) show it stays on one side of the iso-value; otherwise it is halved,
//    front half first, down to 1e-9 cells, where a change of side marks the hit.
// The surface bounds the region where the field is at or above the iso-value, a value equal
// to it (within 1e-12 of the corners' magnitude) counting as inside: the rule of the Exact
// method and of VTK's contour filters, so faces and plateaus at the iso-value are decided. A tiny sub-segment that the
// bounds cannot exclude but that shows no sign change is a tangential touch: when |f| there is below `grazingFraction`
// of the value range the ray is flagged as grazing, since its hit/miss answer flips under a perturbation of that size.
// The search examines at most 20,000 sub-segments per cell and iso-value; a ray that needs more is flagged as grazing
// too.
#pragma once

#include "isokd/Ray.h"
#include "isokd/Volume.h"

namespace isokd
{

struct ReferenceHit
{
  bool found = false;
  double t = Infinity;
  bool grazing = false; ///< a near-tangent touch lies on the ray before the hit (or anywhere, for a miss)
};

/// `valueRange` is the width of the volume's value range (scales the grazing threshold).
ReferenceHit referenceFirstHit(const VolumeView& volume, const IndexRay& ray, const double* isoValues, int isoCount,
  double valueRange, double grazingFraction = 1e-6);

} // namespace isokd
