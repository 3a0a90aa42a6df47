// The camera: vtkCamera's ResetCamera, Azimuth, Elevation and OrthogonalizeViewUp.
#include "isokd/Camera.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace
{
using namespace isokd;

TEST(Camera, ResetCameraMatchesVtkFormula)
{
  // vtkRenderer::ResetCamera: distance = radius / sin(viewAngle / 2) along the old normal.
  Camera camera;
  camera.resetToBounds(glm::dvec3(-1.0, -2.0, 0.0), glm::dvec3(3.0, 2.0, 2.0));
  const double radius = 0.5 * std::sqrt(16.0 + 16.0 + 4.0);
  EXPECT_NEAR(glm::length(camera.position - glm::dvec3(1.0, 0.0, 1.0)), radius / std::sin(M_PI / 12.0), 1e-12);
  EXPECT_NEAR(camera.position.x, 1.0, 1e-12);
  EXPECT_EQ(camera.focalPoint, glm::dvec3(1.0, 0.0, 1.0));
  // Azimuth 90 about +y carries the +z view direction to +x.
  camera.azimuth(90.0);
  EXPECT_NEAR(camera.position.x - 1.0, radius / std::sin(M_PI / 12.0), 1e-9);
  EXPECT_NEAR(camera.position.z, 1.0, 1e-9);
  // Elevation 90 then orthogonalizeViewUp looks straight down.
  camera.elevation(90.0);
  camera.orthogonalizeViewUp();
  EXPECT_NEAR(camera.position.y, radius / std::sin(M_PI / 12.0), 1e-9);
  EXPECT_NEAR(glm::dot(camera.viewUp, glm::normalize(camera.position - camera.focalPoint)), 0.0, 1e-12);
}
} // namespace
