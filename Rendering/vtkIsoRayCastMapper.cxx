#include "vtkIsoRayCastMapper.h"

#include "vtkIsoKdTreeFieldData.h"
#include "vtkIsoScalarView.h"
#include "vtkIsoSceneSettings.h"

#include "isokd/RayCaster.h"
#include "isokd/Threads.h"

#include "vtkCamera.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <limits>
#include <vector>

namespace
{
using isokd::vtk::toGlm;

// Full-viewport quad: colour where a surface was hit (premultiplied by its accumulated opacity,
// blended over what is drawn), the exact depth of the first hit written to the z-buffer.
const char* CompositeShader = R"(
//VTK::System::Dec
in vec2 texCoord;
uniform sampler2D colorTexture;
uniform sampler2D depthTexture;
//VTK::Output::Dec
void main()
{
  vec4 color = texture(colorTexture, texCoord);
  if (color.a == 0.0)
  {
    discard;
  }
  gl_FragData[0] = color;
  gl_FragDepth = texture(depthTexture, texCoord).r;
}
)";

} // namespace

// The mapper's constants are Core's enums (EnumNames.h tables; IsoKD.xml is checked against them).
static_assert(vtkIsoRayCastMapper::EXACT == int(isokd::IntersectionMethod::Exact) &&
    vtkIsoRayCastMapper::NEUBAUER == int(isokd::IntersectionMethod::Neubauer) &&
    vtkIsoRayCastMapper::LINEAR == int(isokd::IntersectionMethod::Linear) &&
    vtkIsoRayCastMapper::MIDPOINT == int(isokd::IntersectionMethod::Midpoint),
  "intersection method constants");
static_assert(vtkIsoRayCastMapper::NONE == int(isokd::Acceleration::None) &&
    vtkIsoRayCastMapper::UNIFORM_GRID == int(isokd::Acceleration::UniformGrid) &&
    vtkIsoRayCastMapper::KD_TREE == int(isokd::Acceleration::KdTree),
  "acceleration constants");

struct vtkIsoRayCastMapper::Internals
{
  // The mapper's own tree, kept until the input, its scalars or the leaf size change.
  std::unique_ptr<isokd::KdTree> Tree;
  std::unique_ptr<isokd::MacroCellGrid> Grid;
  vtkMTimeType TreeTime = 0;
  std::string TreeKey;
  int TreeLeafSize = 0;
  vtkMTimeType GridTime = 0;
  int GridCellSize = 0;
  // The attached tree is parsed (and checked against the scalars) once, then reused until its
  // arrays, the field data or the scalars are modified.
  vtkAbstractArray* AttachedNodes = nullptr;
  vtkMTimeType AttachedTime = 0;
  // An attached tree refused once (other array, stale scalars) is not looked at (nor warned
  // about) again until it changes.
  vtkAbstractArray* RefusedNodes = nullptr;
  vtkMTimeType RefusedTime = 0;
  std::string RefusedKey;

  vtkMTimeType WarnedEmptyTime = 0;

  std::unique_ptr<vtkOpenGLQuadHelper> Quad;
  vtkNew<vtkTextureObject> ColorTexture;
  vtkNew<vtkTextureObject> DepthTexture;
};

vtkStandardNewMacro(vtkIsoRayCastMapper);

//------------------------------------------------------------------------------
vtkIsoRayCastMapper::vtkIsoRayCastMapper()
  : LeafSize(isokd::KdTreeOptions{}.leafSize)
  , Internal(new Internals)
{
  this->SetBlendModeToIsoSurface();
}

//------------------------------------------------------------------------------
vtkIsoRayCastMapper::~vtkIsoRayCastMapper() = default;

//------------------------------------------------------------------------------
void vtkIsoRayCastMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Internal->Quad)
  {
    this->Internal->Quad->ReleaseGraphicsResources(window);
    this->Internal->Quad.reset();
  }
  this->Internal->ColorTexture->ReleaseGraphicsResources(window);
  this->Internal->DepthTexture->ReleaseGraphicsResources(window);
}

//------------------------------------------------------------------------------
void vtkIsoRayCastMapper::Render(vtkRenderer* renderer, vtkVolume* volume)
{
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInput());
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
  if (!input || !window)
  {
    vtkErrorMacro(<< (input ? "vtkIsoRayCastMapper needs an OpenGL render window" : "no input image data"));
    return;
  }
  if (this->BlendMode != vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    vtkErrorMacro("vtkIsoRayCastMapper renders iso-surfaces only: set the blend mode to IsoSurface");
    return;
  }
  if (input->GetNumberOfPoints() == 0)
  {
    // An empty piece (e.g. an MPI rank that holds no part of the volume): nothing to draw here.
    if (this->Internal->WarnedEmptyTime != input->GetMTime())
    {
      vtkWarningMacro("this piece of the volume is empty; nothing is drawn for it");
      this->Internal->WarnedEmptyTime = input->GetMTime();
    }
    return;
  }
  // Step 1: the scalars, as the other volume mappers select them.
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (scalars && cellFlag)
  {
    vtkErrorMacro("vtkIsoRayCastMapper needs point scalars, the selected array is cell data");
    return;
  }
  isokd::vtk::ScalarView scalarView;
  try
  {
    scalarView = isokd::vtk::viewScalars(input, scalars, 0);
  }
  catch (const isokd::InvalidInput& e)
  {
    vtkErrorMacro(<< e.what());
    return;
  }
  const isokd::VolumeView& view = scalarView.view;

  // Step 2: the iso-surfaces, their colours and the shading, from the volume property.
  vtkVolumeProperty* property = volume->GetProperty();
  vtkContourValues* isoValues = property->GetIsoSurfaceValues();
  if (isoValues->GetNumberOfContours() == 0)
  {
    return; // nothing to draw, as the GPU mapper
  }
  isokd::RenderSettings settings;
  isokd::vtk::addSurfacesAndShading(property, settings);
  settings.method = isokd::IntersectionMethod(this->IntersectionMethod); // clamped by its Set
  if (settings.shading.enabled && property->GetIndependentComponents() && scalars &&
    scalars->GetNumberOfComponents() > 1)
  {
    vtkWarningMacro("multi-component scalars: the iso-surface is taken on component 0");
  }
  settings.threads = this->NumberOfThreads;

  // Step 3: camera, viewport and sample distance.
  int width, height, x0, y0;
  renderer->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
  if (width < 1 || height < 1)
  {
    return;
  }
  const int step = this->ImageSampleDistance;
  settings.width = std::max(1, width / step);
  settings.height = std::max(1, height / step);
  vtkCamera* vtkCam = renderer->GetActiveCamera();
  const double aspect = renderer->GetTiledAspectRatio();
  const isokd::Camera camera = isokd::vtk::cameraOf(vtkCam, aspect);

  // Step 4: the volume's placement, clipping planes, cropping and the lights.
  // The image's direction matrix and the volume's matrix: rays are traced in the image's
  // axis-aligned frame.
  const glm::dmat4 volumeToWorld = isokd::vtk::volumeToWorld(volume, input);
  const bool singular = !(glm::determinant(volumeToWorld) != 0.0);
  if (!singular && volumeToWorld != glm::dmat4(1.0))
  {
    settings.worldToVolume = glm::inverse(volumeToWorld); // else the rays stay in world space
  }
  if (this->ClippingPlanes)
  {
    for (int n = 0; n < this->ClippingPlanes->GetNumberOfItems(); ++n)
    {
      vtkPlane* plane = this->ClippingPlanes->GetItem(n);
      const glm::dvec3 normal = toGlm(plane->GetNormal()), origin = toGlm(plane->GetOrigin());
      settings.clipPlanes.emplace_back(normal, -glm::dot(normal, origin));
    }
  }
  if (this->Cropping)
  {
    isokd::vtk::addCropBoxes(this->CroppingRegionPlanes, this->CroppingRegionFlags, settings);
    if (settings.cropBoxes.empty())
    {
      return; // every region cropped away
    }
  }
  isokd::vtk::addLights(renderer, camera, settings);

  // Step 5: opaque geometry already drawn limits the rays (per traced pixel).
  const glm::dmat4 projection = toGlm(vtkCam->GetCompositeProjectionTransformMatrix(aspect, -1.0, 1.0));
  const glm::dmat4 unprojection = glm::inverse(projection);
  if (singular || !isokd::allFinite(unprojection) ||
    (settings.worldToVolume && !isokd::allFinite(*settings.worldToVolume)))
  {
    // A NaN or singular camera or volume matrix: nothing can be traced (and nothing must hang).
    vtkWarningMacro("the camera projection or the volume's matrix is singular or not finite; nothing is drawn");
    return;
  }
  settings.clipToWorld = unprojection; // rays follow VTK's projection (window centre, tiles)
  // Only the pixels the volume's bounds project to can show it (a piece of a distributed
  // volume covers a part of the view): the others are not traced.
  settings.region = isokd::vtk::projectedRegion(
    projection, volumeToWorld, view.boundsMin(), view.boundsMax(), settings.width, settings.height);
  std::vector<float> maxDistance;
  const isokd::RenderSettings::PixelRect& region = settings.region;
  if (!isokd::vtk::aloneInRenderer(renderer, volume) && region.x0 < region.x1 && region.y0 < region.y1)
  {
    const isokd::RayGenerator rays(camera, settings.width, settings.height, unprojection);
    maxDistance.assign(std::size_t(settings.width) * settings.height, std::numeric_limits<float>::infinity());
    settings.maxDistance = maxDistance.data();
    // The window's depths under the traced pixels of the region only (its rows and columns).
    auto windowPixel = [step](int traced, int size) { return std::min(size - 1, traced * step + step / 2); };
    const int zx0 = windowPixel(region.x0, width), zx1 = windowPixel(region.x1 - 1, width);
    const int zy0 = windowPixel(region.y0, height), zy1 = windowPixel(region.y1 - 1, height);
    const int zWidth = zx1 - zx0 + 1;
    std::vector<float> zbuffer(std::size_t(zWidth) * (zy1 - zy0 + 1));
    window->GetZbufferData(x0 + zx0, y0 + zy0, x0 + zx1, y0 + zy1, zbuffer.data());
#pragma omp parallel for num_threads(isokd::resolveThreads(this->NumberOfThreads)) schedule(static)
    for (int y = region.y0; y < region.y1; ++y)
    {
      for (int x = region.x0; x < region.x1; ++x)
      {
        const int px = windowPixel(x, width), py = windowPixel(y, height);
        const float z = zbuffer[std::size_t(py - zy0) * zWidth + (px - zx0)];
        if (z < 1.0f)
        {
          const glm::dvec4 clip(2.0 * (px + 0.5) / width - 1.0, 2.0 * (py + 0.5) / height - 1.0, 2.0 * z - 1.0, 1.0);
          const glm::dvec4 world = unprojection * clip;
          const isokd::Ray ray = rays.ray(x, y);
          maxDistance[std::size_t(y) * settings.width + x] =
            float(glm::dot(glm::dvec3(world) / world.w - ray.origin, ray.direction));
        }
      }
    }
  }

  // Step 6: the structure: the attached tree, else our own (rebuilt only when needed).
  isokd::Accelerator accelerator{ isokd::Acceleration(this->Acceleration), nullptr, nullptr };
  this->LastUsedAttachedTree = false;
  Internals& in = *this->Internal;
  const vtkMTimeType time = std::max(input->GetMTime(), scalars->GetMTime());
  try
  {
    if (this->Acceleration == KD_TREE)
    {
      vtkFieldData* fieldData = input->GetFieldData();
      vtkAbstractArray* nodes = fieldData ? fieldData->GetAbstractArray(isokd::vtk::NodesArrayName) : nullptr;
      const vtkMTimeType attachedTime = nodes ? std::max({ nodes->GetMTime(), fieldData->GetMTime(), time }) : 0;
      if (nodes && in.Tree && in.AttachedNodes == nodes && in.AttachedTime == attachedTime &&
        in.TreeKey == scalarView.key)
      {
        this->LastUsedAttachedTree = true; // parsed and checked in an earlier frame
      }
      else
      {
        std::unique_ptr<isokd::KdTree> attached;
        const bool refusedBefore =
          nodes == in.RefusedNodes && attachedTime == in.RefusedTime && scalarView.key == in.RefusedKey;
        try
        {
          if (nodes && !refusedBefore)
          {
            attached = isokd::vtk::findTree(fieldData, view, scalarView.key);
          }
        }
        catch (const isokd::InvalidInput& e)
        {
          vtkWarningMacro(<< "ignoring the attached kD-tree: " << e.what());
          in.RefusedNodes = nodes;
          in.RefusedTime = attachedTime;
          in.RefusedKey = scalarView.key;
        }
        if (attached)
        {
          in.Tree = std::move(attached);
          in.TreeTime = 0; // not ours: rebuild if it goes away
          in.TreeKey = scalarView.key;
          in.AttachedNodes = nodes;
          in.AttachedTime = attachedTime;
          this->LastUsedAttachedTree = true;
        }
        else if (!in.Tree || in.TreeTime != time || in.TreeKey != scalarView.key || in.TreeLeafSize != this->LeafSize)
        {
          isokd::KdTreeOptions options;
          options.leafSize = this->LeafSize;
          options.threads = this->NumberOfThreads;
          in.Tree = std::make_unique<isokd::KdTree>(view, options);
          in.TreeTime = time;
          in.TreeKey = scalarView.key;
          in.TreeLeafSize = this->LeafSize;
          in.AttachedNodes = nullptr;
          ++this->NumberOfTreeBuilds;
        }
      }
      accelerator.tree = in.Tree.get();
    }
    else if (this->Acceleration == UNIFORM_GRID)
    {
      if (!in.Grid || in.GridTime != time || in.GridCellSize != this->GridCellSize)
      {
        in.Grid = std::make_unique<isokd::MacroCellGrid>(view, this->GridCellSize, this->NumberOfThreads);
        in.GridTime = time;
        in.GridCellSize = this->GridCellSize;
      }
      accelerator.grid = in.Grid.get();
    }
    const isokd::RenderResult result = isokd::render(view, accelerator, camera, settings);
    this->LastRenderSeconds = result.statistics.seconds;
    this->LastRays = result.statistics.rays;
    this->LastHits = result.statistics.hits;
    this->LastIntersectCalls = result.statistics.counters.intersectCalls;
    this->LastRayBoxTests = result.statistics.counters.rayBoxTests;
    this->LastVolumeAccesses = result.statistics.counters.volumeAccesses;

    // Step 7: colour and window depth (Core's, under VTK's projection) into the framebuffer.
    this->DrawImage(window, settings.width, settings.height, result.image.rgba.data(), result.image.windowDepth.data());
  }
  catch (const isokd::InvalidInput& e)
  {
    vtkErrorMacro(<< e.what());
  }
}

//------------------------------------------------------------------------------
void vtkIsoRayCastMapper::DrawImage(
  vtkOpenGLRenderWindow* window, int width, int height, const unsigned char* rgba, const float* depth)
{
  Internals& in = *this->Internal;
  in.ColorTexture->SetContext(window);
  in.DepthTexture->SetContext(window);
  // Tightly packed rows whatever pixel-store state the application (e.g. Qt) left behind.
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glPixelStorei(GL_UNPACK_SKIP_ROWS, 0);
  glPixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
  in.ColorTexture->Create2DFromRaw(width, height, 4, VTK_UNSIGNED_CHAR, const_cast<unsigned char*>(rgba));
  in.DepthTexture->CreateDepthFromRaw(width, height, vtkTextureObject::Float32, VTK_FLOAT, const_cast<float*>(depth));
  for (vtkTextureObject* texture : { in.ColorTexture.Get(), in.DepthTexture.Get() })
  {
    texture->SetMinificationFilter(vtkTextureObject::Nearest);
    texture->SetMagnificationFilter(vtkTextureObject::Nearest);
    texture->SetWrapS(vtkTextureObject::ClampToEdge);
    texture->SetWrapT(vtkTextureObject::ClampToEdge);
  }
  if (!in.Quad)
  {
    in.Quad = std::make_unique<vtkOpenGLQuadHelper>(window, nullptr, CompositeShader, "");
  }
  else
  {
    window->GetShaderCache()->ReadyShaderProgram(in.Quad->Program);
  }
  if (!in.Quad->Program || !in.Quad->Program->GetCompiled())
  {
    vtkErrorMacro("could not compile the compositing shader");
    return;
  }
  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglDepthFunc depthFunc(state);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  state->vtkglEnable(GL_DEPTH_TEST);
  state->vtkglEnable(GL_BLEND); // premultiplied "over": opaque pixels replace, translucent ones blend
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  state->vtkglDepthFunc(GL_LEQUAL);
  state->vtkglDepthMask(GL_TRUE);
  in.ColorTexture->Activate();
  in.DepthTexture->Activate();
  in.Quad->Program->SetUniformi("colorTexture", in.ColorTexture->GetTextureUnit());
  in.Quad->Program->SetUniformi("depthTexture", in.DepthTexture->GetTextureUnit());
  in.Quad->Render();
  in.DepthTexture->Deactivate();
  in.ColorTexture->Deactivate();
}

//------------------------------------------------------------------------------
void vtkIsoRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IntersectionMethod: " << isokd::labelOf(isokd::IntersectionMethod(this->IntersectionMethod)) << "\n";
  os << indent << "Acceleration: " << isokd::labelOf(isokd::Acceleration(this->Acceleration)) << "\n";
  os << indent << "LeafSize: " << this->LeafSize << "\n";
  os << indent << "GridCellSize: " << this->GridCellSize << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "LastRenderSeconds: " << this->LastRenderSeconds << "\n";
  os << indent << "LastRays: " << this->LastRays << "\n";
  os << indent << "LastHits: " << this->LastHits << "\n";
  os << indent << "LastIntersectCalls: " << this->LastIntersectCalls << "\n";
  os << indent << "LastRayBoxTests: " << this->LastRayBoxTests << "\n";
  os << indent << "LastVolumeAccesses: " << this->LastVolumeAccesses << "\n";
  os << indent << "LastUsedAttachedTree: " << this->LastUsedAttachedTree << "\n";
  os << indent << "NumberOfTreeBuilds: " << this->NumberOfTreeBuilds << "\n";
}
