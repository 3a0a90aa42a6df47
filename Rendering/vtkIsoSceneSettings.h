// How a VTK scene maps onto Core's ray caster: the iso-surfaces and shading of the volume
// property, the camera, the renderer's lights, the cropping regions, matrices. Used by
// vtkIsoRayCastMapper; not wrapped (it speaks Core types).
#pragma once

#include "isokd/Camera.h"
#include "isokd/RayCaster.h"

#include <glm/mat4x4.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

class vtkCamera;
class vtkImageData;
class vtkMatrix4x4;
class vtkOpenGLRenderWindow;
class vtkRenderer;
class vtkVolume;
class vtkVolumeMapper;
class vtkVolumeProperty;

namespace isokd::vtk
{
/// VTK's row-major matrix as GLM's column-major one.
glm::dmat4 toGlm(const vtkMatrix4x4* matrix);
inline glm::dvec3 toGlm(const double* v)
{
  return { v[0], v[1], v[2] };
}

/// From the image's axis-aligned frame (where Core traces) to world coordinates: the image's
/// orientation (vtkIsoScalarView.h: its direction matrix), then the volume's own matrix.
glm::dmat4 volumeToWorld(vtkVolume* volume, vtkImageData* image);

/// Every iso-value of `property` with its colour (colour or grey transfer function of
/// component 0 at that value) and opacity (scalar opacity function there, clamped to [0, 1]),
/// and its shading (on/off, ambient, diffuse, specular, power).
void addSurfacesAndShading(vtkVolumeProperty* property, RenderSettings& settings);

/// Core's camera for VTK's; a horizontal view angle becomes the vertical one for `aspect`.
Camera cameraOf(vtkCamera* camera, double aspect);

/// The switched-on lights of `renderer` (headlights shine from the camera; positional and
/// spot lights keep position, attenuation, cone and exponent); one ambient-only light if none.
void addLights(vtkRenderer* renderer, const Camera& camera, RenderSettings& settings);

/// The boxes of the visible cropping regions: two planes per axis cut 27 regions, and bit
/// x + 3y + 9z of `flags` shows region (x, y, z).
void addCropBoxes(const double planes[6], int flags, RenderSettings& settings);

/// The pixel rectangle (of a width x height image under the world -> clip projection
/// `worldToClip`) covering the box [lo, hi] placed by `volumeToWorld`, one pixel wider on each
/// side; the whole image when a corner lies at or behind the eye plane.
PixelRect projectedRegion(const glm::dmat4& worldToClip, const glm::dmat4& volumeToWorld, const glm::dvec3& lo,
  const glm::dvec3& hi, int width, int height);

/// Whether `volume` (drawn by `mapper`) is the only visible prop of `renderer` and the renderer
/// starts from a cleared depth buffer: then nothing opaque was drawn before it and the z-buffer
/// need not be read. A volume whose mapper is `mapper` counts as `volume` (ParaView's LOD volume
/// holds the volume it renders); props with empty bounds draw nothing.
bool aloneInRenderer(vtkRenderer* renderer, vtkVolume* volume, vtkVolumeMapper* mapper);
/// What Core needs to trace one frame of a volume.
struct Frame
{
  Camera camera;
  RenderSettings settings;
};

/// The frame of `volume` (its `input`'s point scalars viewed as `view`) in `renderer`, through
/// `mapper`'s clipping planes and cropping, at one ray per `step` x `step` pixels of the tiled
/// viewport (`width` x `height`): the property's surfaces and shading, the placement, the
/// clipping planes, cropping, lights, VTK's projection and the pixels the volume projects to.
/// Nothing when there is nothing to draw: no iso-value, every cropping region hidden, or a
/// singular or non-finite camera or volume matrix (then one line to `warn`).
std::optional<Frame> frameOf(vtkRenderer* renderer, vtkVolume* volume, vtkVolumeMapper* mapper, vtkImageData* input,
  const VolumeView& view, int width, int height, int step, const std::function<void(const std::string&)>& warn);

/// The ray distances (SceneEmbedding::maxDistance) of the opaque geometry already drawn in
/// `window`, from its z-buffer under the traced pixels of the frame's region (one traced pixel
/// per `step` window pixels of the viewport at `x0`, `y0`), infinity elsewhere; empty when the
/// region is.
std::vector<float> opaqueDistances(
  vtkOpenGLRenderWindow* window, int x0, int y0, int width, int height, int step, const Frame& frame, int threads);
} // namespace isokd::vtk
