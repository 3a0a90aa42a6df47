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
#include "vtkOpenGLRenderWindow.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPropCollection.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include "isokd/Threads.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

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

PixelRect projectedRegion(const glm::dmat4& worldToClip, const glm::dmat4& volumeToWorld, const glm::dvec3& lo,
  const glm::dvec3& hi, int width, int height)
{
  PixelRect whole{ 0, 0, width, height };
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
      settings.scene.cropBoxes.emplace_back(
        glm::dvec3(cuts[0][i], cuts[1][j], cuts[2][k]), glm::dvec3(cuts[0][i + 1], cuts[1][j + 1], cuts[2][k + 1]));
    }
  }
}

bool aloneInRenderer(vtkRenderer* renderer, vtkVolume* volume, vtkVolumeMapper* mapper)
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
    // ParaView's vtkPVLODVolume renders through an inner vtkVolume: the prop in the renderer is
    // the outer one, whose mapper is ours. A prop with empty bounds has no geometry to draw
    // (ParaView's representations keep such actors visible).
    auto* other = vtkVolume::SafeDownCast(prop);
    const double* bounds = prop->GetBounds();
    const bool ours = prop == volume || (other && other->GetMapper() == mapper);
    if (!ours && prop->GetVisibility() && !(bounds && !vtkMath::AreBoundsInitialized(bounds)))
    {
      return false;
    }
  }
  return true;
}

std::optional<Frame> frameOf(vtkRenderer* renderer, vtkVolume* volume, vtkVolumeMapper* mapper, vtkImageData* input,
  const VolumeView& view, int width, int height, int step, const std::function<void(const std::string&)>& warn)
{
  vtkVolumeProperty* property = volume->GetProperty();
  if (property->GetIsoSurfaceValues()->GetNumberOfContours() == 0)
  {
    return std::nullopt; // nothing to draw, as the GPU mapper
  }
  Frame frame;
  RenderSettings& settings = frame.settings;
  addSurfacesAndShading(property, settings);
  settings.width = std::max(1, width / step);
  settings.height = std::max(1, height / step);
  vtkCamera* vtkCam = renderer->GetActiveCamera();
  const double aspect = renderer->GetTiledAspectRatio();
  frame.camera = cameraOf(vtkCam, aspect);
  // The image's direction matrix and the volume's matrix: rays are traced in the image's
  // axis-aligned frame.
  const glm::dmat4 toWorld = volumeToWorld(volume, input);
  if (!isAffine(toWorld))
  {
    // A rotation, scale or shear keeps the iso-surface a trilinear field along straight rays;
    // a projective matrix (w != 1) bends the volume and has no such trace.
    warn("the volume's matrix is projective (its last row is not 0 0 0 1); nothing is drawn");
    return std::nullopt;
  }
  const bool singular = !(glm::determinant(toWorld) != 0.0);
  if (!singular && toWorld != glm::dmat4(1.0))
  {
    settings.scene.worldToVolume = glm::inverse(toWorld); // else the rays stay in world space
  }
  if (vtkPlaneCollection* planes = mapper->GetClippingPlanes())
  {
    for (int n = 0; n < planes->GetNumberOfItems(); ++n)
    {
      vtkPlane* plane = planes->GetItem(n);
      const glm::dvec3 normal = toGlm(plane->GetNormal()), origin = toGlm(plane->GetOrigin());
      settings.scene.clipPlanes.emplace_back(normal, -glm::dot(normal, origin));
    }
  }
  if (mapper->GetCropping())
  {
    addCropBoxes(mapper->GetCroppingRegionPlanes(), mapper->GetCroppingRegionFlags(), settings);
    if (settings.scene.cropBoxes.empty())
    {
      return std::nullopt; // every region cropped away
    }
  }
  addLights(renderer, frame.camera, settings);
  const glm::dmat4 projection = toGlm(vtkCam->GetCompositeProjectionTransformMatrix(aspect, -1.0, 1.0));
  const glm::dmat4 unprojection = glm::inverse(projection);
  if (singular || !allFinite(unprojection) ||
    (settings.scene.worldToVolume && !allFinite(*settings.scene.worldToVolume)))
  {
    // A NaN or singular camera or volume matrix: nothing can be traced (and nothing must hang).
    warn("the camera projection or the volume's matrix is singular or not finite; nothing is drawn");
    return std::nullopt;
  }
  settings.scene.clipToWorld = unprojection; // rays follow VTK's projection (window centre, tiles)
  // Only the pixels the volume's bounds project to can show it (a piece of a distributed
  // volume covers a part of the view): the others are not traced.
  settings.scene.region =
    projectedRegion(projection, toWorld, view.boundsMin(), view.boundsMax(), settings.width, settings.height);
  return frame;
}

std::vector<float> opaqueDistances(
  vtkOpenGLRenderWindow* window, int x0, int y0, int width, int height, int step, const Frame& frame, int threads)
{
  const RenderSettings& settings = frame.settings;
  const PixelRect& region = settings.scene.region;
  if (!(region.x0 < region.x1 && region.y0 < region.y1))
  {
    return {};
  }
  const glm::dmat4& unprojection = *settings.scene.clipToWorld;
  const RayGenerator rays(frame.camera, settings.width, settings.height, unprojection);
  std::vector<float> distances(std::size_t(settings.width) * settings.height, std::numeric_limits<float>::infinity());
  // The window's depths under the traced pixels of the region only (its rows and columns).
  auto windowPixel = [step](int traced, int size) { return std::min(size - 1, traced * step + step / 2); };
  const int zx0 = windowPixel(region.x0, width), zx1 = windowPixel(region.x1 - 1, width);
  const int zy0 = windowPixel(region.y0, height), zy1 = windowPixel(region.y1 - 1, height);
  const int zWidth = zx1 - zx0 + 1;
  std::vector<float> zbuffer(std::size_t(zWidth) * (zy1 - zy0 + 1));
  window->GetZbufferData(x0 + zx0, y0 + zy0, x0 + zx1, y0 + zy1, zbuffer.data());
#pragma omp parallel for num_threads(resolveThreads(threads)) schedule(static)
  for (int y = region.y0; y < region.y1; ++y)
  {
    for (int x = region.x0; x < region.x1; ++x)
    {
      const int px = windowPixel(x, width), py = windowPixel(y, height);
      const float z = zbuffer[std::size_t(py - zy0) * zWidth + (px - zx0)];
      if (z < 1.0f)
      {
        distances[std::size_t(y) * settings.width + x] = float(distanceAtWindowDepth(
          unprojection, rays.ray(x, y), 2.0 * (px + 0.5) / width - 1.0, 2.0 * (py + 0.5) / height - 1.0, z));
      }
    }
  }
  return distances;
}

} // namespace isokd::vtk
