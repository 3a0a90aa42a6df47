// Camera operations replicating vtkCamera / vtkRenderer, and pixel-centre ray generation.
#include "isokd/Camera.h"

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/gtx/rotate_vector.hpp>

#include <cmath>
#include <cstring>
#include <string>

namespace isokd
{

namespace
{
/// vtkCamera's horizontal axis: cross(viewUp, viewPlaneNormal), normalized.
glm::dvec3 sideways(const Camera& c)
{
  const glm::dvec3 normal = glm::normalize(c.position - c.focalPoint);
  return glm::normalize(glm::cross(c.viewUp, normal));
}
double radians(double degrees)
{
  return degrees * glm::pi<double>() / 180.0;
}
} // namespace

void Camera::resetToBounds(const glm::dvec3& lo, const glm::dvec3& hi, double aspect)
{
  const glm::dvec3 normal = glm::normalize(position - focalPoint);
  const glm::dvec3 center = 0.5 * (lo + hi);
  const glm::dvec3 w = hi - lo;
  double radius = glm::dot(w, w);
  radius = radius == 0.0 ? 1.0 : radius;
  radius = std::sqrt(radius) * 0.5;
  double angle = radians(viewAngle);
  double scale = radius;
  if (aspect < 1.0)
  {
    // A tall window: the horizontal extent is the tighter one.
    angle = 2.0 * std::atan(std::tan(angle * 0.5) * aspect);
    scale = radius / aspect;
  }
  const double distance = radius / std::sin(angle * 0.5);
  if (std::fabs(glm::dot(glm::normalize(viewUp), normal)) > 0.999)
  {
    viewUp = glm::dvec3(-viewUp.z, viewUp.x, viewUp.y);
  }
  focalPoint = center;
  position = center + distance * normal;
  parallelScale = scale;
}

void Camera::elevation(double degrees)
{
  const glm::dvec3 axis = -sideways(*this);
  position = focalPoint + glm::rotate(position - focalPoint, radians(degrees), axis);
}

void Camera::azimuth(double degrees)
{
  position = focalPoint + glm::rotate(position - focalPoint, radians(degrees), glm::normalize(viewUp));
}

void Camera::zoom(double factor)
{
  if (!(factor > 0.0) || !std::isfinite(factor))
  {
    throw InvalidInput("camera zoom must be a positive number");
  }
  if (parallelProjection)
  {
    parallelScale /= factor;
  }
  else
  {
    viewAngle /= factor;
  }
}

void Camera::orthogonalizeViewUp()
{
  const glm::dvec3 normal = glm::normalize(position - focalPoint);
  viewUp = glm::normalize(glm::cross(normal, sideways(*this)));
}

void Camera::validate() const
{
  const glm::dvec3 d = focalPoint - position;
  for (int a = 0; a < 3; ++a)
  {
    if (!std::isfinite(position[a]) || !std::isfinite(focalPoint[a]) || !std::isfinite(viewUp[a]))
    {
      throw InvalidInput("camera position, focal point and view up must be finite");
    }
  }
  if (glm::dot(d, d) == 0.0)
  {
    throw InvalidInput("camera position and focal point coincide");
  }
  const double up = glm::length(viewUp);
  if (up == 0.0 || glm::length(glm::cross(glm::normalize(d), viewUp / up)) < 1e-9)
  {
    throw InvalidInput("camera view up is zero or parallel to the view direction");
  }
  if (parallelProjection ? !(parallelScale > 0.0 && std::isfinite(parallelScale))
                         : !(viewAngle > 0.0 && viewAngle < 180.0))
  {
    throw InvalidInput(parallelProjection ? "parallel scale must be a positive finite number"
                                          : "view angle must lie strictly between 0 and 180 degrees");
  }
}

namespace
{
bool finite(const glm::dvec3& v)
{
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
} // namespace

RayGenerator::RayGenerator(const Camera& camera, int width, int height)
  : eye_(camera.position)
  , width_(width)
  , height_(height)
  , parallel_(camera.parallelProjection)
{
  camera.validate();
  if (width < 1 || height < 1)
  {
    throw InvalidInput("image size must be at least 1x1, got " + std::to_string(width) + "x" + std::to_string(height));
  }
  if (std::int64_t(width) * height > MaxImagePixels)
  {
    throw InvalidInput("image size " + std::to_string(width) + "x" + std::to_string(height) + " exceeds " +
      std::to_string(MaxImagePixels) + " pixels");
  }
  forward_ = glm::normalize(camera.focalPoint - camera.position);
  right_ = glm::normalize(glm::cross(forward_, camera.viewUp));
  up_ = glm::cross(right_, forward_);
  const double aspect = double(width) / double(height);
  const double halfHeight = parallel_ ? camera.parallelScale : std::tan(radians(camera.viewAngle) * 0.5);
  const double halfWidth = halfHeight * aspect;
  // Finite inputs can still overflow (e.g. position 1e308 and focal point -1e308): every ray
  // would then be NaN. Refuse such a camera here rather than trace non-finite rays.
  if (!finite(forward_) || !finite(right_) || !finite(up_) || !std::isfinite(halfWidth) || !std::isfinite(halfHeight))
  {
    throw InvalidInput("camera gives no finite view frame (coordinates too large or too close together)");
  }
  halfWidth_ = halfWidth;
  halfHeight_ = halfHeight;
  placePixels(halfWidth, halfHeight);
}

namespace
{
/// Pixel i's centre of n across the image, in [-1, 1].
double pixelCentre(int i, int n)
{
  return 2.0 * (i + 0.5) / n - 1.0;
}
} // namespace

Ray RayGenerator::rayAt(double x, double y) const
{
  // pixelCentre's arithmetic with i + 0.5 replaced by x (exact for a centre: i + 0.5 is a double).
  const double ndcX = 2.0 * x / width_ - 1.0, ndcY = 2.0 * y / height_ - 1.0;
  if (projected_)
  {
    return projectedRay(clipColumns_[0] * ndcX + clipColumns_[1] * ndcY);
  }
  return planeRay(ndcX * halfWidth_, ndcY * halfHeight_);
}

void RayGenerator::placePixels(double halfWidth, double halfHeight)
{
  columns_.resize(width_);
  rows_.resize(height_);
  for (int x = 0; x < width_; ++x)
  {
    columns_[x] = pixelCentre(x, width_) * halfWidth;
  }
  for (int y = 0; y < height_; ++y)
  {
    rows_[y] = pixelCentre(y, height_) * halfHeight;
  }
}

RayGenerator::RayGenerator(const Camera& camera, int width, int height, const glm::dmat4& clipToWorld)
  : RayGenerator(camera, width, height)
{
  if (!allFinite(clipToWorld))
  {
    throw InvalidInput("the camera's projection is singular or not finite");
  }
  projected_ = true;
  clipColumns_[0] = clipToWorld[0];
  clipColumns_[1] = clipToWorld[1];
  // The terms of glm's matrix-vector product at the pixel centres in normalized device
  // coordinates, in its order of operations (so each ray's point is the product's to the last
  // bit), computed once instead of a product per pixel.
  for (int x = 0; x < width; ++x)
  {
    const glm::dvec4 term = clipToWorld[0] * pixelCentre(x, width);
    for (int c = 0; c < 4; ++c)
    {
      columnTerms_[c].push_back(term[c]);
    }
  }
  for (int y = 0; y < height; ++y)
  {
    rowTerms_.push_back(clipToWorld[1] * pixelCentre(y, height));
  }
  farTerm_ = clipToWorld[2] * 1.0 + clipToWorld[3] * 1.0;
  nearTerm_ = clipToWorld[2] * -1.0 + clipToWorld[3] * 1.0;
}

} // namespace isokd
