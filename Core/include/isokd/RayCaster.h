// The OpenMP iso-surface ray caster: one primary ray per pixel, first hit among several
// iso-values (each with its own colour and opacity), Blinn–Phong shading with the analytic
// gradient of the trilinear field, a depth value per pixel and a background colour. Surfaces
// with opacity below 1 are composited front to back: after such a hit the ray goes on to the
// next exact crossing of any surface, until it meets an opaque one, the accumulated opacity
// reaches 0.99 (early termination), or it leaves the volume. Pixels are independent and
// counters are integer sums, so image and statistics are identical for any thread count.
#pragma once

#include "isokd/Camera.h"
#include "isokd/CellMaskCache.h"
#include "isokd/KdTree.h"
#include "isokd/MacroCellGrid.h"
#include "isokd/Statistics.h"
#include "isokd/Types.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

namespace isokd
{

struct IsoSurface
{
  double value = 0.0;
  glm::dvec3 color{ 1.0 };
  double opacity = 1.0; ///< in [0, 1]; below 1 the surface is composited over what lies behind
};

/// Blinn–Phong coefficients (as vtkVolumeProperty) with a headlight at the camera.
/// A light as vtkLight describes one. Directional: `direction` points from the surface towards
/// the light (world, unit). Positional: at `position`, dimmed by 1 / (a0 + a1 d + a2 d^2) at
/// distance d, and a spot light when `coneAngle` < 90 degrees (lit inside the cone around
/// -`direction`, falling off with cos^exponent).
struct Light
{
  glm::dvec3 direction{ 0.0, 0.0, 1.0 };
  glm::dvec3 color{ 1.0 };
  double intensity = 1.0;
  bool positional = false;
  glm::dvec3 position{ 0.0 };
  glm::dvec3 attenuation{ 1.0, 0.0, 0.0 };
  double coneAngle = 90.0;
  double exponent = 1.0;
};

struct Shading
{
  bool enabled = true;
  double ambient = 0.1;
  double diffuse = 0.7;
  double specular = 0.3;
  double specularPower = 20.0;
  /// Empty: one white headlight at the camera (the default of vtkRenderer).
  std::vector<Light> lights;
  /// Hard shadows: a light's diffuse and specular terms reach a hit only through the exact
  /// iso-surfaces between it and the light (one occlusion ray per light; translucent surfaces
  /// let 1 - opacity through, opaque ones nothing). Shadowed points keep their ambient term.
  bool shadows = false;
  /// Ambient occlusion: this many rays (0: off, at most 256) over the hemisphere of the surface
  /// normal, cosine-weighted; the ambient and diffuse terms are scaled by the fraction of them
  /// that meet no iso-surface within ambientOcclusionRadius (translucent ones count by opacity).
  int ambientOcclusionSamples = 0;
  /// The ambient-occlusion rays' length in world units; 0: a tenth of the volume's bounding-box
  /// diagonal.
  double ambientOcclusionRadius = 0.0;
};

/// Pixels [x0, x1) x [y0, y1) of an image (clamped to it where used).
struct PixelRect
{
  int x0 = 0, y0 = 0, x1 = 1 << 30, y1 = 1 << 30;
};

/// How the volume sits in a scene: filled by the VTK mapper (the CLI sets the placement only);
/// every part optional.
struct SceneEmbedding
{
  /// the volume's placement: world -> volume data coordinates (affine; ray parameters are kept)
  std::optional<glm::dmat4> worldToVolume;
  /// world planes (a, b, c, d): the part with a x + b y + c z + d < 0 is cut away, exactly per ray
  std::vector<glm::dvec4> clipPlanes;
  /// cropping: when not empty, only the union of these boxes (volume data coordinates) is shown
  std::vector<std::pair<glm::dvec3, glm::dvec3>> cropBoxes;
  /// the inverse of the world -> clip projection of the image (see RayGenerator); rays come from it
  std::optional<glm::dmat4> clipToWorld;
  /// empty, or per pixel (width*height) the ray distance of opaque geometry already drawn
  /// (distanceAtWindowDepth of the z-buffer); rays stop there
  std::vector<float> maxDistance;
  /// the pixels that can show the volume (e.g. its projected bounds): only these are traced,
  /// the others are background (alpha 0, no depth)
  PixelRect region;
};

/// What to draw and how: the user's choices, and the scene the volume is embedded in.
struct RenderSettings
{
  int width = 512;
  int height = 512;
  std::vector<IsoSurface> surfaces;
  IntersectionMethod method = IntersectionMethod::Exact;
  Shading shading;
  glm::dvec3 background{ 0.0 };
  int threads = 0;                      ///< 0: all OpenMP threads
  int tileSize = 32;                    ///< pixels per tile edge (rounded up to 32); scheduled dynamically
  std::function<void(double)> progress; ///< fraction done, from one thread; may be empty
  /// Trace 8x8 pixel blocks as coherent packets (PacketTraversal.h): the same image, depths and
  /// hits as ray by ray, faster. Off: every ray traverses alone, and the counters are the
  /// per-ray ray-box tests of Schilling 2009 (`isokd stats`).
  bool coherentPackets = true;
  /// Also record, per pixel, the cell of the first crossing and the grid point nearest it
  /// (RenderedImage::hitCell, nearestPoint): what a hardware selection pass reports as the
  /// picked cell and point. Off: those buffers are empty.
  bool recordHitCells = false;
  /// The widest kernel the frame may use: the CPU's widest (widestInstructionSet) at most, and
  /// the environment variable ISOKD_ISA (sse2, avx2 or avx512), where set, narrows it further
  /// (for tools and tests). RenderStatistics::kernel says which ran.
  InstructionSet instructionSet = InstructionSet::Avx512;
  SceneEmbedding scene;
};

/// An allocator whose elements are default-initialised (left as they are for numbers), so that
/// the ray caster's threads write each pixel once instead of after a serial fill.
template<class T>
struct DefaultInitAllocator : std::allocator<T>
{
  template<class U>
  struct rebind
  {
    using other = DefaultInitAllocator<U>;
  };
  using std::allocator<T>::allocator;
  template<class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>)
  {
    ::new (static_cast<void*>(p)) U;
  }
  template<class U, class... Args>
  void construct(U* p, Args&&... args)
  {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
/// One value per pixel (four for colour), row by row from the bottom row.
template<class T>
using PixelBuffer = std::vector<T, DefaultInitAllocator<T>>;

/// RGBA8 pixels and per-pixel depth, row 0 at the bottom (VTK's image order).
struct RenderedImage
{
  int width = 0;
  int height = 0;
  /// the pixels traced (SceneEmbedding::region within the image); all others show the background
  PixelRect traced;
  /// width*height*4: the surfaces composited over the background colour, alpha = their
  /// accumulated opacity (255 where an opaque surface was hit, 0 where none)
  PixelBuffer<std::uint8_t> rgba;
  PixelBuffer<float> depth;         ///< ray distance of the first hit, +inf where no surface was hit
  PixelBuffer<std::int8_t> surface; ///< index of the iso-surface hit first, -1 for background
  /// with SceneEmbedding::clipToWorld: the hit's window depth in [0, 1] under that projection
  /// (OpenGL's convention, what a z-buffer holds), 1 where no surface was hit; else empty
  PixelBuffer<float> windowDepth;
  /// with RenderSettings::recordHitCells: the cell (i, j, k) of the first crossing, and the
  /// grid point nearest that crossing (nearestGridPoint), {-1, -1, -1} where no surface was hit;
  /// else empty
  PixelBuffer<CellIndex> hitCell;
  PixelBuffer<CellIndex> nearestPoint;
};

struct RenderResult
{
  RenderedImage image;
  RenderStatistics statistics;
};

/// Renders `volume` as seen by `camera`. Throws InvalidInput for a bad volume, camera, image
/// size, no iso-surface, a non-finite iso-value or a missing structure. `recycled`: an earlier
/// frame's image, whose buffers this frame's image takes over (their memory is already mapped:
/// no page faults for a new 13 MB per 1024² frame; every pixel is written again).
RenderResult render(const VolumeView& volume, const Accelerator& accelerator, const Camera& camera,
  const RenderSettings& settings, RenderedImage recycled = {});

/// The window depth (OpenGL's z-buffer value, in [0, 1]) of a world point under the world ->
/// clip projection `worldToClip`: what RenderedImage::windowDepth holds for a hit.
double windowDepthOf(const glm::dmat4& worldToClip, const glm::dvec3& point);

/// Its inverse along a ray: the distance along `ray` (unit direction) of the point at window
/// depth `depth` seen at normalized device coordinates (ndcX, ndcY) in [-1, 1], `clipToWorld`
/// inverting the projection. Turns a z-buffer into SceneEmbedding::maxDistance.
double distanceAtWindowDepth(const glm::dmat4& clipToWorld, const Ray& ray, double ndcX, double ndcY, double depth);

/// Shaded colour of a hit: Blinn–Phong on the two-sided surface normal, for the shading's
/// lights (a headlight when it has none).
glm::dvec3 shadeHit(const glm::dvec3& gradientWorld, const glm::dvec3& rayDirection, const glm::dvec3& color,
  const Shading& shading, const glm::dvec3& hitPoint = glm::dvec3(0.0));

} // namespace isokd
