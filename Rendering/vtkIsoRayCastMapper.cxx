#include "vtkIsoRayCastMapper.h"

#include "vtkIsoImageCompositor.h"
#include "vtkIsoScalarView.h"
#include "vtkIsoSceneSettings.h"
#include "vtkIsoStructureCache.h"

#include "isokd/RayCaster.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <optional>
#include <string>
#include <utility>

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
  isokd::vtk::StructureCache Structures;
  isokd::vtk::ImageCompositor Compositor;
  isokd::RenderedImage Image; ///< the last frame's, its buffers reused by the next
  vtkMTimeType WarnedEmptyTime = 0;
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
  this->Internal->Compositor.releaseGraphicsResources(window);
}

//------------------------------------------------------------------------------
bool vtkIsoRayCastMapper::IsEmptyPiece(vtkImageData* input)
{
  if (input->GetNumberOfPoints() > 0)
  {
    return false;
  }
  // An empty piece (e.g. an MPI rank that holds no part of the volume): nothing to draw here.
  if (this->Internal->WarnedEmptyTime != input->GetMTime())
  {
    vtkWarningMacro("this piece of the volume is empty; nothing is drawn for it");
    this->Internal->WarnedEmptyTime = input->GetMTime();
  }
  return true;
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
  if (this->IsEmptyPiece(input))
  {
    return;
  }
  Internals& in = *this->Internal;
  // The scalars, as the other volume mappers select them.
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (scalars && cellFlag)
  {
    vtkErrorMacro("vtkIsoRayCastMapper needs point scalars, the selected array is cell data");
    return;
  }
  auto warn = [this](const std::string& message) { vtkWarningMacro(<< message); };
  try
  {
    const isokd::vtk::ScalarView view = isokd::vtk::viewScalars(input, scalars, 0);
    int width, height, x0, y0;
    renderer->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
    if (width < 1 || height < 1)
    {
      return;
    }
    std::optional<isokd::vtk::Frame> frame =
      isokd::vtk::frameOf(renderer, volume, this, input, view.view, width, height, this->ImageSampleDistance, warn);
    if (!frame)
    {
      return;
    }
    isokd::RenderSettings& settings = frame->settings;
    settings.method = isokd::IntersectionMethod(this->IntersectionMethod); // clamped by its Set
    settings.threads = this->NumberOfThreads;
    if (settings.shading.enabled && volume->GetProperty()->GetIndependentComponents() &&
      scalars->GetNumberOfComponents() > 1)
    {
      vtkWarningMacro("multi-component scalars: the iso-surface is taken on component 0");
    }
    if (!isokd::vtk::aloneInRenderer(renderer, volume, this))
    {
      // Opaque geometry already drawn limits the rays (per traced pixel).
      settings.scene.maxDistance = isokd::vtk::opaqueDistances(
        window, x0, y0, width, height, this->ImageSampleDistance, *frame, this->NumberOfThreads);
    }
    const isokd::Accelerator accelerator = in.Structures.get(input, scalars, view,
      { isokd::Acceleration(this->Acceleration), this->LeafSize, this->GridCellSize, this->NumberOfThreads }, warn);
    this->LastUsedAttachedTree = in.Structures.usedAttachedTree();
    this->NumberOfTreeBuilds = in.Structures.treeBuilds();
    isokd::RenderResult result = isokd::render(view.view, accelerator, frame->camera, settings, std::move(in.Image));
    this->LastRenderSeconds = result.statistics.seconds;
    this->LastRays = result.statistics.rays;
    this->LastHits = result.statistics.hits;
    this->LastIntersectCalls = result.statistics.counters.intersectCalls;
    this->LastRayBoxTests = result.statistics.counters.rayBoxTests;
    this->LastVolumeAccesses = result.statistics.counters.volumeAccesses;
    // Colour and window depth (Core's, under VTK's projection) into the framebuffer.
    const bool opaque = std::none_of(settings.surfaces.begin(), settings.surfaces.end(),
      [](const isokd::IsoSurface& surface) { return surface.opacity < 1.0; });
    if (!in.Compositor.draw(window, result.image, opaque))
    {
      vtkErrorMacro("could not compile the compositing shader");
    }
    in.Image = std::move(result.image);
  }
  catch (const isokd::InvalidInput& e)
  {
    vtkErrorMacro(<< e.what());
  }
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
