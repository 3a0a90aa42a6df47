/**
 * @class   vtkIsoRayCastMapper
 * @brief   CPU iso-surface ray casting of vtkImageData with exact trilinear intersection
 *
 * A drop-in for vtkGPUVolumeRayCastMapper in iso-surface blend mode on machines without a
 * GPU: the iso-values come from vtkVolumeProperty::GetIsoSurfaceValues(), each surface's
 * colour from the property's colour transfer function at its value, shading from the
 * property (ShadeOn/Off, ambient, diffuse, specular, specular power) and the renderer's
 * lights. Every pixel shows the first point where its ray meets the trilinear iso-surface
 * (Marmitt et al. 2004), found through a min/max kD-tree: the one vtkIsoKdTreeFilter attached
 * to the input when there is one (never rebuilt then), otherwise one the mapper builds and
 * keeps until the input changes. Perspective and parallel cameras, vtkVolume transforms,
 * spacing and origin, clipping planes (exact per ray), cropping regions (any of the 27-region
 * flags), headlights, directional, point and spot lights, and ImageSampleDistance are honoured; the surface is
 * composited with opaque geometry through the depth buffer both ways (it hides what lies behind it and is hidden by
 * what lies in front), per pixel. OpenMP threads; the image is the same for any thread count.
 */
#ifndef vtkIsoRayCastMapper_h
#define vtkIsoRayCastMapper_h

#include "IsoKDRenderingModule.h"
#include "vtkVolumeMapper.h"

#include <memory>
#include <string>

class vtkHardwareSelector;
class vtkImageData;
class vtkOpenGLRenderWindow;
#ifndef __VTK_WRAP__
namespace isokd
{
struct PickedPoint;
struct RenderedImage;
}
#endif

class ISOKDRENDERING_EXPORT vtkIsoRayCastMapper : public vtkVolumeMapper
{
public:
  static vtkIsoRayCastMapper* New();
  vtkTypeMacro(vtkIsoRayCastMapper, vtkVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum IntersectionMethods
  {
    EXACT = 0,
    NEUBAUER = 1,
    LINEAR = 2,
    MIDPOINT = 3
  };
  enum Accelerations
  {
    NONE = 0,
    UNIFORM_GRID = 1,
    KD_TREE = 2
  };

  ///@{
  /**
   * Ray/cell intersection: EXACT (default), NEUBAUER, LINEAR or MIDPOINT.
   */
  vtkSetClampMacro(IntersectionMethod, int, EXACT, MIDPOINT);
  vtkGetMacro(IntersectionMethod, int);
  ///@}

  ///@{
  /**
   * How cells are found: KD_TREE (default), UNIFORM_GRID or NONE (every cell on the ray).
   */
  vtkSetClampMacro(Acceleration, int, NONE, KD_TREE);
  vtkGetMacro(Acceleration, int);
  ///@}

  ///@{
  /**
   * Leaf size of the kD-tree the mapper builds itself (default 8, Core's) and macro-cell size of the
   * uniform grid (default 8).
   */
  vtkSetClampMacro(LeafSize, int, 1, VTK_INT_MAX);
  vtkGetMacro(LeafSize, int);
  vtkSetClampMacro(GridCellSize, int, 1, VTK_INT_MAX);
  vtkGetMacro(GridCellSize, int);
  ///@}

  ///@{
  /**
   * Trace one ray per ImageSampleDistance x ImageSampleDistance pixels (default 1), for
   * interaction; the image is stretched over the viewport.
   */
  vtkSetClampMacro(ImageSampleDistance, int, 1, 64);
  vtkGetMacro(ImageSampleDistance, int);
  ///@}

  ///@{
  /**
   * Hard shadows on the exact surface from the renderer's lights (default off): a light reaches
   * a hit only through the iso-surfaces between them, translucent ones letting 1 - opacity
   * through. Also on while the renderer's UseShadows is on (VTK's flag for shadow maps).
   */
  vtkSetMacro(Shadows, bool);
  vtkGetMacro(Shadows, bool);
  vtkBooleanMacro(Shadows, bool);
  ///@}

  ///@{
  /**
   * Ambient occlusion: rays per hit over the normal's hemisphere, 0 (default: off) to 256; the
   * ambient and diffuse light are scaled by the fraction that meets no iso-surface within
   * AmbientOcclusionRadius (world units; 0, the default: a tenth of the volume's diagonal).
   */
  vtkSetClampMacro(AmbientOcclusionSamples, int, 0, 256);
  vtkGetMacro(AmbientOcclusionSamples, int);
  vtkSetClampMacro(AmbientOcclusionRadius, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(AmbientOcclusionRadius, double);
  ///@}

  ///@{
  /**
   * OpenMP threads; 0 (default) uses all.
   */
  vtkSetClampMacro(NumberOfThreads, int, 0, VTK_INT_MAX);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /**
   * Statistics of the last render: seconds, rays, hits and the counters of Schilling 2009, the
   * shadow and ambient-occlusion rays; whether the tree came from the input
   * (vtkIsoKdTreeFilter) and how many trees the mapper built.
   */
  vtkGetMacro(LastRenderSeconds, double);
  vtkGetMacro(LastRays, vtkIdType);
  vtkGetMacro(LastHits, vtkIdType);
  vtkGetMacro(LastIntersectCalls, vtkIdType);
  vtkGetMacro(LastRayBoxTests, vtkIdType);
  vtkGetMacro(LastVolumeAccesses, vtkIdType);
  vtkGetMacro(LastOcclusionRays, vtkIdType);
  /// The instruction set of Core's frame kernel that traced the last frame: sse2, avx2 or
  /// avx512 (the CPU's widest; the environment variable ISOKD_ISA narrows it).
  const char* GetLastKernel() const { return this->LastKernel.c_str(); }
  vtkGetMacro(LastUsedAttachedTree, bool);
  vtkGetMacro(NumberOfTreeBuilds, int);
  ///@}

  void Render(vtkRenderer* renderer, vtkVolume* volume) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

protected:
  vtkIsoRayCastMapper();
  ~vtkIsoRayCastMapper() override;

  int IntersectionMethod = EXACT;
  int Acceleration = KD_TREE;
  int LeafSize;
  int GridCellSize = 8;
  int ImageSampleDistance = 1;
  int NumberOfThreads = 0;
  bool Shadows = false;
  int AmbientOcclusionSamples = 0;
  double AmbientOcclusionRadius = 0.0;

  double LastRenderSeconds = 0.0;
  vtkIdType LastRays = 0;
  vtkIdType LastHits = 0;
  vtkIdType LastIntersectCalls = 0;
  vtkIdType LastRayBoxTests = 0;
  vtkIdType LastVolumeAccesses = 0;
  vtkIdType LastOcclusionRays = 0;
  std::string LastKernel;
  bool LastUsedAttachedTree = false;
  int NumberOfTreeBuilds = 0;

private:
  vtkIsoRayCastMapper(const vtkIsoRayCastMapper&) = delete;
  void operator=(const vtkIsoRayCastMapper&) = delete;

  /// Whether `input` holds no points (warned once per change of the input).
  bool IsEmptyPiece(vtkImageData* input);

  friend class vtkIsoPicker;
  /// What a frame of `volume` in `renderer` traces: the scalars, the frame, the structure
  /// (false when nothing can be drawn; `quiet`: without errors and warnings, for picking).
  struct Prepared;
  bool PrepareFrame(vtkRenderer* renderer, vtkVolume* volume, bool quiet, Prepared& prepared);
#ifndef __VTK_WRAP__
  /// A hardware selection pass: the pass's ids over the pixels where `frame` (traced with
  /// `prepared`, unshaded) shows the surface (vtkIsoSelectionIds.h).
  void DrawSelectionIds(vtkHardwareSelector* selector, vtkOpenGLRenderWindow* window, const Prepared& prepared,
    isokd::RenderedImage& frame);
  /// The first crossing under display point (x, y) (window pixels) that the next Render of
  /// `volume` in `renderer` shows there, through the same frame and structure (vtkIsoPicker).
  bool PickFirstHit(vtkRenderer* renderer, vtkVolume* volume, double x, double y, isokd::PickedPoint& picked);
#endif

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
