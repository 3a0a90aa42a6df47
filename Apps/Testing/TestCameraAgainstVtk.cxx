// Core's camera operations against vtkRenderer::ResetCamera and vtkCamera: the default view
// of isokd must be the one ../shared/bench/anchors_vtk.py renders.
#include "isokd/Camera.h"

#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkRenderer.h>

#include <gtest/gtest.h>

namespace
{
void expectNear(const glm::dvec3& ours, const double* vtk, double tolerance, const char* what)
{
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_NEAR(ours[a], vtk[a], tolerance) << what << "[" << a << "]";
  }
}

void compare(const double bounds[6], double aspect, double elevation, double azimuth, double zoom)
{
  vtkNew<vtkRenderer> renderer;
  renderer->SetAspect(aspect, 1.0); // what ComputeAspect would set for a window of this shape
  renderer->ResetCamera(const_cast<double*>(bounds));
  vtkCamera* vtk = renderer->GetActiveCamera();
  vtk->Elevation(elevation);
  vtk->Azimuth(azimuth);
  vtk->OrthogonalizeViewUp();
  vtk->Zoom(zoom);

  isokd::Camera ours;
  ours.resetToBounds(glm::dvec3(bounds[0], bounds[2], bounds[4]), glm::dvec3(bounds[1], bounds[3], bounds[5]), aspect);
  ours.elevation(elevation);
  ours.azimuth(azimuth);
  ours.orthogonalizeViewUp();
  ours.zoom(zoom);

  const double scale = 1e-9 * (1.0 + std::abs(bounds[1] - bounds[0]) + std::abs(bounds[3] - bounds[2]));
  expectNear(ours.position, vtk->GetPosition(), 1e3 * scale, "position");
  expectNear(ours.focalPoint, vtk->GetFocalPoint(), scale, "focal point");
  expectNear(ours.viewUp, vtk->GetViewUp(), 1e-9, "view up");
  EXPECT_NEAR(ours.viewAngle, vtk->GetViewAngle(), 1e-12);
  EXPECT_NEAR(ours.parallelScale, vtk->GetParallelScale(), scale);
}

TEST(CameraAgainstVtk, EngineDefaultView)
{
  const double engine[6] = { 0, 255, 0, 255, 0, 127 };
  compare(engine, 1.0, 30, 30, 1.0);
}

TEST(CameraAgainstVtk, NonUnitSpacingTallWindowAndZoom)
{
  const double headsq[6] = { 0, 63 * 3.2, 0, 63 * 3.2, 0, 92 * 1.5 };
  compare(headsq, 0.6, 30, 30, 1.0);
  compare(headsq, 1.7, -45, 120, 2.5);
  const double offset[6] = { -10, 5, 3, 4, 100, 140 };
  compare(offset, 1.0, 80, -30, 0.5);
}
} // namespace
