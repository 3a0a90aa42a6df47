// Analytic test volumes that the project generates itself: the Marschner–Lobb signal, signed
// distance fields of a sphere and a torus, and a linear ramp. Used as the embedded default
// data (Data/) and by the tests, where their closed forms give exact expected hits.
#pragma once

#include "isokd/Volume.h"

#include <functional>
#include <vector>

namespace isokd
{

/// A volume that owns its float scalars.
struct FloatVolume
{
  std::vector<float> scalars;
  VolumeView view;
};

/// Samples `field(x, y, z)` at the points origin + (i,j,k) * spacing.
FloatVolume sampleField(const std::array<int, 3>& dimensions, const glm::dvec3& origin, const glm::dvec3& spacing,
  const std::function<double(const glm::dvec3&)>& field);

/// Marschner & Lobb (1994): ρ(x,y,z) on [-1,1]³ with f_M = 6, α = 0.25; iso 0.5 is the classic.
double marschnerLobb(const glm::dvec3& p);
FloatVolume marschnerLobbVolume(int n);

/// Signed distance to a sphere of `radius` around `center` (negative inside).
FloatVolume sphereDistanceVolume(int n, const glm::dvec3& center, double radius);

/// Signed distance to a torus around the z axis through the volume centre, on [-1,1]³.
FloatVolume torusDistanceVolume(int n, double majorRadius, double minorRadius);

} // namespace isokd
