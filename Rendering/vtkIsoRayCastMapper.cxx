#include "vtkIsoRayCastMapper.h"

#include "vtkIsoImageCompositor.h"
#include "vtkIsoScalarView.h"
#include "vtkIsoSceneSettings.h"
#include "vtkIsoSelectionIds.h"
#include "vtkIsoStructureCache.h"

#include "isokd/Picking.h"
#include "isokd/RayCaster.h"

#include "vtkDataArray.h"
#include "vtkHardwareSelector.h"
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
struct vtkIsoRayCastMapper::Prepared
{
  vtkDataArray* Scalars = nullptr;
  isokd::vtk::ScalarView View;
  int Width = 0, Height = 0, X0 = 0, Y0 = 0; ///< the tiled viewport, in window pixels
  isokd::vtk::Frame Frame;
  isokd::Accelerator Accelerator;
};

//------------------------------------------------------------------------------
bool vtkIsoRayCastMapper::PrepareFrame(vtkRenderer* renderer, vtkVolume* volume, bool quiet, Prepared& p)
{
  auto error = [&](const std::string& message)
  {
    if (!quiet)
    {
      vtkErrorMacro(<< message);
    }
  };
  auto warn = [this, quiet](const std::string& message)
  {
    if (!quiet)
    {
      vtkWarningMacro(<< message);
    }
  };
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInput());
  if (!input)
  {
    error("no input image data");
    return false;
  }
  if (this->BlendMode != vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    error("vtkIsoRayCastMapper renders iso-surfaces only: set the blend mode to IsoSurface");
    return false;
  }
  if (quiet ? input->GetNumberOfPoints() == 0 : this->IsEmptyPiece(input))
  {
    return false;
  }
  // The scalars, as the other volume mappers select them.
  int cellFlag = 0;
  p.Scalars = vtkAbstractMapper::GetScalars(
    input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (p.Scalars && cellFlag)
  {
    error("vtkIsoRayCastMapper needs point scalars, the selected array is cell data");
    return false;
  }
  p.View = isokd::vtk::viewScalars(input, p.Scalars, 0);
  renderer->GetTiledSizeAndOrigin(&p.Width, &p.Height, &p.X0, &p.Y0);
  if (p.Width < 1 || p.Height < 1)
  {
    return false;
  }
  std::optional<isokd::vtk::Frame> frame =
    isokd::vtk::frameOf(renderer, volume, this, input, p.View.view, p.Width, p.Height, this->ImageSampleDistance, warn);
  if (!frame)
  {
    return false;
  }
  p.Frame = std::move(*frame);
  p.Frame.settings.method = isokd::IntersectionMethod(this->IntersectionMethod); // clamped by its Set
  p.Frame.settings.threads = this->NumberOfThreads;
  p.Frame.settings.shading.shadows = this->Shadows || renderer->GetUseShadows();
  p.Frame.settings.shading.ambientOcclusionSamples = this->AmbientOcclusionSamples;
  p.Frame.settings.shading.ambientOcclusionRadius = this->AmbientOcclusionRadius;
  p.Accelerator = this->Internal->Structures.get(input, p.Scalars, p.View,
    { isokd::Acceleration(this->Acceleration), this->LeafSize, this->GridCellSize, this->NumberOfThreads }, warn);
  this->LastUsedAttachedTree = this->Internal->Structures.usedAttachedTree();
  this->NumberOfTreeBuilds = this->Internal->Structures.treeBuilds();
  return true;
}

//------------------------------------------------------------------------------
void vtkIsoRayCastMapper::Render(vtkRenderer* renderer, vtkVolume* volume)
{
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
  if (!window)
  {
    vtkErrorMacro("vtkIsoRayCastMapper needs an OpenGL render window");
    return;
  }
  Internals& in = *this->Internal;
  try
  {
    Prepared p;
    if (!this->PrepareFrame(renderer, volume, false, p))
    {
      return;
    }
    isokd::RenderSettings& settings = p.Frame.settings;
    vtkHardwareSelector* selector = renderer->GetSelector();
    if (selector)
    {
      settings.shading.enabled = false; // a selection pass draws ids, not colours: no shading, no secondary rays
    }
    else if (settings.shading.enabled && volume->GetProperty()->GetIndependentComponents() &&
      p.Scalars->GetNumberOfComponents() > 1)
    {
      vtkWarningMacro("multi-component scalars: the iso-surface is taken on component 0");
    }
    // (A selection pass leaves that to the depth test: the selector of points draws its passes
    // over the depth of a normal frame, where this surface's own depth would stop the rays.)
    if (!selector && !isokd::vtk::aloneInRenderer(renderer, volume, this))
    {
      // Opaque geometry already drawn limits the rays (per traced pixel).
      settings.scene.maxDistance = isokd::vtk::opaqueDistances(
        window, p.X0, p.Y0, p.Width, p.Height, this->ImageSampleDistance, p.Frame, this->NumberOfThreads);
    }
    isokd::RenderResult result =
      isokd::render(p.View.view, p.Accelerator, p.Frame.camera, settings, std::move(in.Image));
    if (selector)
    {
      this->DrawSelectionIds(selector, window, p, result.image);
      in.Image = std::move(result.image);
      return;
    }
    this->LastRenderSeconds = result.statistics.seconds;
    this->LastRays = result.statistics.rays;
    this->LastHits = result.statistics.hits;
    this->LastIntersectCalls = result.statistics.counters.intersectCalls;
    this->LastRayBoxTests = result.statistics.counters.rayBoxTests;
    this->LastVolumeAccesses = result.statistics.counters.volumeAccesses;
    this->LastOcclusionRays = result.statistics.counters.occlusionRays;
    this->LastKernel = result.statistics.kernel;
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
void vtkIsoRayCastMapper::DrawSelectionIds(
  vtkHardwareSelector* selector, vtkOpenGLRenderWindow* window, const Prepared& p, isokd::RenderedImage& frame)
{
  // The ids of the rays through the pixels' corners (vtkIsoSelectionIds.h), where `frame` (the
  // picture's rays) shows the surface, at its depths.
  isokd::RenderSettings corners = p.Frame.settings;
  corners.recordHitCells = true;
  corners.scene.clipToWorld = isokd::vtk::throughPixelCorners(*corners.scene.clipToWorld, p.Width, p.Height);
  const isokd::RenderResult cornerRays = isokd::render(p.View.view, p.Accelerator, p.Frame.camera, corners);
  selector->BeginRenderProp(); // sets the pass's value of the prop
  if (selector->GetCurrentPass() == vtkHardwareSelector::COMPOSITE_INDEX_PASS)
  {
    selector->RenderCompositeIndex(1); // not a composite dataset: index 0 (+ 1), as VTK's mappers
  }
  isokd::vtk::writeSelectionIds(selector, p.View.view.dimensions, cornerRays.image, frame);
  if (!this->Internal->Compositor.draw(window, frame, true))
  {
    vtkErrorMacro("could not compile the compositing shader");
  }
  selector->EndRenderProp();
}

//------------------------------------------------------------------------------
bool vtkIsoRayCastMapper::PickFirstHit(
  vtkRenderer* renderer, vtkVolume* volume, double x, double y, isokd::PickedPoint& picked)
{
  try
  {
    Prepared p;
    if (!renderer || !volume || !this->PrepareFrame(renderer, volume, true, p))
    {
      return false;
    }
    // Display pixel x covers [x, x + 1) of the window; the frame traces one ray per step x step
    // pixels of the viewport, pixel (i, j) centred on its block: at step 1 the pixel's own ray.
    const isokd::RenderSettings& settings = p.Frame.settings;
    const double step = this->ImageSampleDistance;
    const double ix = (x + 0.5 - p.X0) / step, iy = (y + 0.5 - p.Y0) / step;
    if (!(ix >= 0.0 && ix <= settings.width && iy >= 0.0 && iy <= settings.height))
    {
      return false; // outside the viewport
    }
    picked = isokd::pickFirstHit(p.View.view, p.Accelerator, p.Frame.camera, settings, ix, iy);
    return picked.hit;
  }
  catch (const isokd::InvalidInput&)
  {
    return false;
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
  os << indent << "Shadows: " << (this->Shadows ? "On" : "Off") << "\n";
  os << indent << "AmbientOcclusionSamples: " << this->AmbientOcclusionSamples << "\n";
  os << indent << "AmbientOcclusionRadius: " << this->AmbientOcclusionRadius << "\n";
  os << indent << "LastRenderSeconds: " << this->LastRenderSeconds << "\n";
  os << indent << "LastRays: " << this->LastRays << "\n";
  os << indent << "LastHits: " << this->LastHits << "\n";
  os << indent << "LastIntersectCalls: " << this->LastIntersectCalls << "\n";
  os << indent << "LastRayBoxTests: " << this->LastRayBoxTests << "\n";
  os << indent << "LastVolumeAccesses: " << this->LastVolumeAccesses << "\n";
  os << indent << "LastOcclusionRays: " << this->LastOcclusionRays << "\n";
  os << indent << "LastKernel: " << (this->LastKernel.empty() ? "(none yet)" : this->LastKernel) << "\n";
  os << indent << "LastUsedAttachedTree: " << this->LastUsedAttachedTree << "\n";
  os << indent << "NumberOfTreeBuilds: " << this->NumberOfTreeBuilds << "\n";
}
