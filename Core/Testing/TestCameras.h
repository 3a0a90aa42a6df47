// An oblique camera off every axis for the ray tests (TestCamera.cxx, TestRayBundle.cxx), and an
// off-axis projection of each kind for it.
#pragma once

#include "isokd/Camera.h"

#include <glm/gtc/matrix_transform.hpp>

namespace isokd::testing
{

inline Camera obliqueCamera(bool parallel = false)
{
  Camera camera;
  camera.position = glm::dvec3(3.1, -2.2, 7.3);
  camera.focalPoint = glm::dvec3(0.2, 0.4, -0.3);
  camera.viewUp = glm::dvec3(0.1, 1.0, 0.2);
  camera.viewAngle = 41.0;
  camera.parallelScale = 2.3;
  camera.parallelProjection = parallel;
  return camera;
}

/// An off-axis projection: orthographic for a parallel camera, else a perspective frustum.
inline glm::dmat4 offAxisProjection(bool parallel)
{
  return parallel ? glm::ortho(-2.1, 1.7, -1.3, 1.9, 0.5, 30.0) : glm::frustum(-0.31, 0.27, -0.22, 0.19, 0.5, 30.0);
}

} // namespace isokd::testing
