// The VTK scene as Core's render settings (see the header).
#include "vtkIsoSceneSettings.h"

#include "vtkIsoScalarView.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkImageData.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPropCollection.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <limits>

namespace isokd::vtk
{

glm::dmat4 toGlm(const vtkMatrix4x4* matrix)
{
  glm::dmat4 g;
  for (int row = 0; row < 4; ++row)
  {
    for (int column = 0; column < 4; ++column)
    {
      g[column][row] = matrix->GetElement(row, column);
    }
  }
  return g;
}

glm::dmat4 volumeToWorld(vtkVolume* volume, vtkImageData* image)
{
  return toGlm(volume->GetMatrix()) * orientation(image);
}

RenderSettings::PixelRect projectedRegion(const glm::dmat4& worldToClip, const glm::dmat4& volumeToWorld,
  const glm::dvec3& lo, const glm::dvec3& hi, int width, int height)
{
  RenderSettings::PixelRect whole{ 0, 0, width, height };
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (int corner = 0; corner < 8; ++corner)
  {
    const glm::dvec4 clip = worldToClip * (volumeToWorld * glm::dvec4(boxCorner(lo, hi, corner), 1.0));
    if (!(clip.w > 0.0))
    {
      return whole; // the box reaches behind the eye: its projection is not bounded by its corners
    }
    const double x = (0.5 * clip.x / clip.w + 0.5) * width, y = (0.5 * clip.y / clip.w + 0.5) * height;
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  if (!(std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) && std::isfinite(y1)))
  {
    return whole;
  }
  auto clampTo = [](double v, int n) { return int(std::max(0.0, std::min(double(n), v))); };
  return { clampTo(std::floor(x0) - 1.0, width), clampTo(std::floor(y0) - 1.0, height),
    clampTo(std::ceil(x1) + 1.0, width), clampTo(std::ceil(y1) + 1.0, height) };
}

void addSurfacesAndShading(vtkVolumeProperty* property, RenderSettings& settings)
{
  vtkContourValues* isoValues = property->GetIsoSurfaceValues();
  for (int n = 0; n < isoValues->GetNumberOfContours(); ++n)
  {
    const double iso = isoValues->GetValue(n);
    double rgb[3] = { 1.0, 1.0, 1.0 };
    if (property->GetColorChannels(0) == 3)
    {
      property->GetRGBTransferFunction(0)->GetColor(iso, rgb);
    }
    else
    {
      rgb[0] = rgb[1] = rgb[2] = property->GetGrayTransferFunction(0)->GetValue(iso);
    }
    // Each surface's opacity from the scalar opacity function at its value, as VTK's GPU mapper
    // composites iso-surfaces (the default function is 1 everywhere: opaque).
    const double opacity = property->GetScalarOpacity(0)->GetValue(iso);
    settings.surfaces.push_back(
      { iso, glm::dvec3(rgb[0], rgb[1], rgb[2]), opacity > 0.0 ? (opacity < 1.0 ? opacity : 1.0) : 0.0 });
  }
  settings.shading.enabled = property->GetShade(0) != 0;
  settings.shading.ambient = property->GetAmbient(0);
  settings.shading.diffuse = property->GetDiffuse(0);
  settings.shading.specular = property->GetSpecular(0);
  settings.shading.specularPower = property->GetSpecularPower(0);
}

Camera cameraOf(vtkCamera* view, double aspect)
{
  Camera camera;
  camera.position = toGlm(view->GetPosition());
  camera.focalPoint = toGlm(view->GetFocalPoint());
  camera.viewUp = toGlm(view->GetViewUp());
  camera.parallelProjection = view->GetParallelProjection() != 0;
  camera.parallelScale = view->GetParallelScale();
  camera.viewAngle = view->GetViewAngle();
  if (view->GetUseHorizontalViewAngle())
  {
    camera.viewAngle = 2.0 *
      vtkMath::DegreesFromRadians(std::atan(std::tan(vtkMath::RadiansFromDegrees(camera.viewAngle) / 2.0) / aspect));
  }
  return camera;
}

void addLights(vtkRenderer* renderer, const Camera& camera, RenderSettings& settings)
{
  const glm::dvec3 towardsCamera = glm::normalize(camera.position - camera.focalPoint);
  vtkLightCollection* lights = renderer->GetLights();
  lights->InitTraversal();
  bool anyLight = false;
  while (vtkLight* light = lights->GetNextItem())
  {
    if (!light->GetSwitch())
    {
      continue;
    }
    anyLight = true;
    Light l;
    l.color = toGlm(light->GetDiffuseColor());
    l.intensity = light->GetIntensity();
    double position[3], focal[3];
    light->GetTransformedPosition(position);
    light->GetTransformedFocalPoint(focal);
    l.direction = toGlm(position) - toGlm(focal);
    if (light->LightTypeIsHeadlight() || glm::length(l.direction) == 0.0)
    {
      l.direction = towardsCamera;
    }
    l.direction = glm::normalize(l.direction);
    if (light->GetPositional() && !light->LightTypeIsHeadlight())
    {
      l.positional = true;
      l.position = toGlm(position);
      l.attenuation = toGlm(light->GetAttenuationValues());
      l.coneAngle = light->GetConeAngle();
      l.exponent = light->GetExponent();
    }
    settings.shading.lights.push_back(l);
  }
  if (!anyLight)
  {
    settings.shading.lights.push_back({ towardsCamera, glm::dvec3(1.0), 0.0 }); // ambient only
  }
}

void addCropBoxes(const double planes[6], int flags, RenderSettings& settings)
{
  const double far = std::numeric_limits<double>::max();
  const double cuts[3][4] = { { -far, planes[0], planes[1], far }, { -far, planes[2], planes[3], far },
    { -far, planes[4], planes[5], far } };
  for (int region = 0; region < 27; ++region)
  {
    if (flags & (1 << region))
    {
      const int i = region % 3, j = (region / 3) % 3, k = region / 9;
      settings.cropBoxes.emplace_back(
        glm::dvec3(cuts[0][i], cuts[1][j], cuts[2][k]), glm::dvec3(cuts[0][i + 1], cuts[1][j + 1], cuts[2][k + 1]));
    }
  }
}

bool aloneInRenderer(vtkRenderer* renderer, vtkVolume* volume)
{
  if (renderer->GetPreserveDepthBuffer())
  {
    return false;
  }
  vtkPropCollection* props = renderer->GetViewProps();
  vtkCollectionSimpleIterator it;
  props->InitTraversal(it);
  while (vtkProp* prop = props->GetNextProp(it))
  {
    if (prop != volume && prop->GetVisibility())
    {
      return false;
    }
  }
  return true;
}

} // namespace isokd::vtk
