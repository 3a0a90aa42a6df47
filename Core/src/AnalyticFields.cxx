// Sampling of the analytic fields onto regular grids.
#include "isokd/AnalyticFields.h"

#include <glm/geometric.hpp>

#include <cmath>

namespace isokd
{

FloatVolume sampleField(const std::array<int, 3>& dimensions, const glm::dvec3& origin, const glm::dvec3& spacing,
  const std::function<double(const glm::dvec3&)>& field)
{
  FloatVolume v;
  v.scalars.resize(std::size_t(dimensions[0]) * dimensions[1] * dimensions[2]);
  std::size_t n = 0;
  for (int k = 0; k < dimensions[2]; ++k)
  {
    for (int j = 0; j < dimensions[1]; ++j)
    {
      for (int i = 0; i < dimensions[0]; ++i)
      {
        v.scalars[n++] = float(field(origin + glm::dvec3(i, j, k) * spacing));
      }
    }
  }
  v.view.scalars = v.scalars.data();
  v.view.type = ScalarType::Float32;
  v.view.dimensions = dimensions;
  v.view.origin = origin;
  v.view.spacing = spacing;
  return v;
}

double marschnerLobb(const glm::dvec3& p)
{
  constexpr double alpha = 0.25, frequency = 6.0;
  const double r = std::sqrt(p.x * p.x + p.y * p.y);
  const double rho = std::cos(2.0 * M_PI * frequency * std::cos(M_PI * r / 2.0));
  return (1.0 - std::sin(M_PI * p.z / 2.0) + alpha * (1.0 + rho)) / (2.0 * (1.0 + alpha));
}

namespace
{
FloatVolume unitCube(int n, const std::function<double(const glm::dvec3&)>& field)
{
  const double h = 2.0 / (n - 1);
  return sampleField({ n, n, n }, glm::dvec3(-1.0), glm::dvec3(h), field);
}
} // namespace

FloatVolume marschnerLobbVolume(int n)
{
  return unitCube(n, marschnerLobb);
}

FloatVolume sphereDistanceVolume(int n, const glm::dvec3& center, double radius)
{
  return unitCube(n, [=](const glm::dvec3& p) { return glm::length(p - center) - radius; });
}

FloatVolume torusDistanceVolume(int n, double majorRadius, double minorRadius)
{
  return unitCube(n,
    [=](const glm::dvec3& p)
    {
      const double ring = std::sqrt(p.x * p.x + p.y * p.y) - majorRadius;
      return std::sqrt(ring * ring + p.z * p.z) - minorRadius;
    });
}

} // namespace isokd
