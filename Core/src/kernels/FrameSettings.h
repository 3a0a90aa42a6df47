// What render() and pickFirstHit() share before a ray is traced: the settings' checks and
// the region of the image that is traced.
#pragma once

#include "isokd/RayCaster.h"

namespace isokd::detail
{
/// Most scene lights that cast shadows (checkSettings refuses more).
constexpr int MaxShadowLights = 16;

/// Throws InvalidInput for settings no frame can be drawn with (no or too many iso-values,
/// non-finite values, opacities or shading, a singular or projective placement, a structure that
/// was not built or belongs to other dimensions).
void checkSettings(const VolumeView& volume, const Accelerator& accelerator, const RenderSettings& settings);

/// The region of the image that is traced (SceneEmbedding::region clamped to the image).
PixelRect tracedRegion(const RenderSettings& settings);
} // namespace isokd::detail
