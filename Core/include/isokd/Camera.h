// Pinhole and orthographic cameras with VTK's conventions (vertical view angle in degrees,
// parallel scale = half the view height, image row 0 at the bottom), and the few vtkCamera /
// vtkRenderer operations the command-line tool needs to frame a volume exactly as VTK does:
// ResetCamera(bounds), Elevation, Azimuth, Zoom, OrthogonalizeViewUp.
#pragma once

#include "isokd/Ray.h"

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

namespace isokd
{

/// Whether every entry of `m` is finite (a singular matrix inverts to infinities or NaN).
inline bool allFinite(const glm::dmat4& m)
{
  bool finite = true;
  for (int column = 0; column < 4; ++column)
  {
    for (int row = 0; row < 4; ++row)
    {
      finite = finite && std::isfinite(m[column][row]);
    }
  }
  return finite;
}

/// Whether `m` is affine (last row 0 0 0 1): it maps straight rays to straight rays with their
/// parameters kept, as the ray caster's placement needs.
inline bool isAffine(const glm::dmat4& m)
{
  return m[0][3] == 0.0 && m[1][3] == 0.0 && m[2][3] == 0.0 && m[3][3] == 1.0;
}

struct Camera
{
  glm::dvec3 position{ 0.0, 0.0, 1.0 };
  glm::dvec3 focalPoint{ 0.0 };
  glm::dvec3 viewUp{ 0.0, 1.0, 0.0 };
  double viewAngle = 30.0; ///< vertical, degrees (perspective)
  bool parallelProjection = false;
  double parallelScale = 1.0; ///< half the view height in world units (parallel)

  /// vtkRenderer::ResetCamera(bounds): look at the box centre from along the current view
  /// plane normal, far enough that the bounding sphere fits the view angle.
  void resetToBounds(const glm::dvec3& lo, const glm::dvec3& hi, double aspect = 1.0);
  /// vtkCamera::Elevation: rotate the position about the focal point and the camera's
  /// horizontal axis (view up is kept; call orthogonalizeViewUp afterwards as VTK scripts do).
  void elevation(double degrees);
  /// vtkCamera::Azimuth: rotate the position about the view-up vector through the focal point.
  void azimuth(double degrees);
  /// vtkCamera::Zoom: divides the view angle (perspective) or parallel scale (parallel).
  void zoom(double factor);
  void orthogonalizeViewUp();

  /// Throws InvalidInput when the camera cannot form rays (coincident position and focal
  /// point, view up along the view direction, view angle outside (0,180), non-finite values).
  void validate() const;
};

/// Calls f(n, i, j) for each pixel (i, j), i < width, j < height, of a block of pixels, n its entry
/// in the block's order (RayGenerator::blockOfRaysIn and the packets traced from it), n = 0, 1,
/// ... in turn: 2x2 squares of pixels, the squares row by row, when width and height are even,
/// so that each group of four rays in the lanes of a vector (PacketCells.h) lies close together
/// and shares more of the cells it passes than a row of four would; else row by row.
template<class F>
inline void forEachBlockPixel(int width, int height, F&& f)
{
  if (width % 2 != 0 || height % 2 != 0)
  {
    for (int j = 0, n = 0; j < height; ++j)
    {
      for (int i = 0; i < width; ++i)
      {
        f(n++, i, j);
      }
    }
    return;
  }
  for (int j = 0, n = 0; j < height; j += 2)
  {
    for (int i = 0; i < width; i += 2)
    {
      f(n++, i, j);
      f(n++, i + 1, j);
      f(n++, i, j + 1);
      f(n++, i + 1, j + 1);
    }
  }
}

/// Precomputed camera frame for generating the ray through the centre of each pixel.
class RayGenerator
{
public:
  /// Largest image (16384 x 16384): its colour, depth and surface buffers take ~3 GiB.
  static constexpr std::int64_t MaxImagePixels = std::int64_t(1) << 28;

  RayGenerator(const Camera& camera, int width, int height);
  /// Rays from a full projection instead: `clipToWorld` inverts the world -> clip matrix of the
  /// pixels (normalized device coordinates in [-1,1]^3), so window centres, tiles and
  /// off-axis projections of VTK cameras come out right. Perspective rays start at the
  /// camera position, parallel rays on the near plane.
  RayGenerator(const Camera& camera, int width, int height, const glm::dmat4& clipToWorld);
  /// Ray through pixel (x, y) of the image (0 <= x < width, 0 <= y < height), y = 0 the bottom
  /// row; unit direction, t = world distance.
  Ray ray(int x, int y) const;
  /// Ray through the image point (x, y), 0 <= x <= width, 0 <= y <= height, pixel (i, j)'s
  /// centre at (i + 0.5, j + 0.5) (VTK's display coordinates): at a centre ray(i, j) to the
  /// last bit (the same operations), between centres the projection of that point.
  Ray rayAt(double x, double y) const;
  /// Whether the rays share their direction (a parallel projection) rather than their origin.
  bool parallel() const { return parallel_; }
  /// The rays of the pixels (x + i, y + j), i < width, j < height (width * height at most
  /// RaysByComponent::MaxRays), in the block's order (forEachBlockPixel) in `out`: each ray(x + i,
  /// y + j) to the last bit, L::count at a time where the block's sides are even (else by ray())
  /// and a whole block at once, so that the square roots and divisions of its rays overlap. L
  /// is a lane type of Core's kernels, which define this (src/kernels/BlockOfRays.h) for theirs.
  template<class L>
  void blockOfRaysIn(int x, int y, int width, int height, RaysByComponent& out) const;

private:
  /// The ray through the point whose clipToWorld terms of columns 0 and 1 add up to
  /// `columnAndRow` (with a projection), or through (u, v) of the image plane (without).
  Ray projectedRay(const glm::dvec4& columnAndRow) const;
  Ray planeRay(double u, double v) const;
  /// Fills columns_ and rows_ for the image plane's half extents.
  void placePixels(double halfWidth, double halfHeight);

  glm::dvec3 eye_, forward_, right_, up_;
  double halfWidth_, halfHeight_;
  glm::dvec4 clipColumns_[2]; ///< columns 0 and 1 of clipToWorld (with a projection)
  int width_, height_;
  bool parallel_;
  bool projected_ = false;
  /// For a projection, glm's clipToWorld * (u, v, z, 1) = (M0 u + M1 v) + (M2 z + M3) in parts:
  /// M0 u per column (by component: columnTerms_[c][x]), M1 v per row, and M2 z + M3 for the
  /// far (z = 1) and near (z = -1) planes.
  std::vector<double> columnTerms_[4];
  std::vector<glm::dvec4> rowTerms_;
  glm::dvec4 farTerm_{ 0.0 }, nearTerm_{ 0.0 };
  /// Without a projection: each column's and row's pixel centre on the image plane, computed
  /// once instead of a division per pixel.
  std::vector<double> columns_, rows_;
};

// Inline: called once per pixel, its result is copied straight into the traced packet.
inline Ray RayGenerator::ray(int x, int y) const
{
  if (projected_)
  {
    const glm::dvec4 column(columnTerms_[0][x], columnTerms_[1][x], columnTerms_[2][x], columnTerms_[3][x]);
    return projectedRay(column + rowTerms_[y]);
  }
  return planeRay(columns_[x], rows_[y]);
}

inline Ray RayGenerator::projectedRay(const glm::dvec4& columnAndRow) const
{
  Ray r;
  const glm::dvec4 farPoint = columnAndRow + farTerm_;
  const glm::dvec3 b = glm::dvec3(farPoint) / farPoint.w;
  if (parallel_)
  {
    const glm::dvec4 nearPoint = columnAndRow + nearTerm_;
    r.origin = glm::dvec3(nearPoint) / nearPoint.w;
  }
  else
  {
    r.origin = eye_; // perspective rays all leave the eye
  }
  r.direction = glm::normalize(b - r.origin);
  return r;
}

inline Ray RayGenerator::planeRay(double u, double v) const
{
  Ray r;
  if (parallel_)
  {
    r.origin = eye_ + u * right_ + v * up_;
    r.direction = forward_;
  }
  else
  {
    r.origin = eye_;
    r.direction = glm::normalize(forward_ + u * right_ + v * up_);
  }
  return r;
}

} // namespace isokd
