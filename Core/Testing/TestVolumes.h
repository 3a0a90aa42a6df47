// Small volumes for the Core tests: owned typed scalars with a view, and seeded random fills.
#pragma once

#include "isokd/Volume.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

namespace isokd::testing
{

template<class T>
struct OwnedVolume
{
  std::vector<T> scalars;
  VolumeView view;

  OwnedVolume(std::array<int, 3> dims, glm::dvec3 spacing = glm::dvec3(1.0), glm::dvec3 origin = glm::dvec3(0.0))
    : scalars(std::size_t(std::max(dims[0], 0)) * std::max(dims[1], 0) * std::max(dims[2], 0))
  {
    view.scalars = scalars.data();
    view.dimensions = dims;
    view.spacing = spacing;
    view.origin = origin;
    view.type = scalarTypeOf();
  }
  T& at(int i, int j, int k)
  {
    return scalars[i + std::size_t(view.dimensions[0]) * (j + std::size_t(view.dimensions[1]) * k)];
  }
  static ScalarType scalarTypeOf()
  {
    if constexpr (std::is_same_v<T, std::int8_t>)
      return ScalarType::Int8;
    else if constexpr (std::is_same_v<T, std::uint8_t>)
      return ScalarType::UInt8;
    else if constexpr (std::is_same_v<T, std::int16_t>)
      return ScalarType::Int16;
    else if constexpr (std::is_same_v<T, std::uint16_t>)
      return ScalarType::UInt16;
    else if constexpr (std::is_same_v<T, std::int32_t>)
      return ScalarType::Int32;
    else if constexpr (std::is_same_v<T, std::uint32_t>)
      return ScalarType::UInt32;
    else if constexpr (std::is_same_v<T, float>)
      return ScalarType::Float32;
    else
      return ScalarType::Float64;
  }
};

/// The eight scalar types of Core, for typed tests.
using AllScalarTypes =
  ::testing::Types<std::int8_t, std::uint8_t, std::int16_t, std::uint16_t, std::int32_t, std::uint32_t, float, double>;

/// Smooth-ish random data: a few random blobs plus noise, spread over the type's useful range
/// (integer types use most of their range, so float rounding of node ranges is exercised).
template<class T>
OwnedVolume<T> randomVolume(std::array<int, 3> dims, std::uint32_t seed)
{
  OwnedVolume<T> v(dims);
  std::mt19937 rng(seed);
  double lo = 0.0, hi = 1.0;
  if constexpr (std::is_integral_v<T>)
  {
    lo = double(std::numeric_limits<T>::min());
    hi = double(std::numeric_limits<T>::max());
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (T& x : v.scalars)
  {
    x = T(lo + (hi - lo) * unit(rng));
  }
  return v;
}

} // namespace isokd::testing

#include "kernels/FirstHit.h"

namespace isokd::testing
{
/// A volume with both acceleration structures built, answering first-hit queries.
struct Accelerated
{
  VolumeView view;
  MacroCellGrid grid;
  KdTree tree;

  explicit Accelerated(const VolumeView& v, int leafSize = 4, int brickSize = 8)
    : view(v)
    , grid(v, brickSize)
    , tree(v,
        [&]
        {
          KdTreeOptions o;
          o.leafSize = leafSize;
          return o;
        }())
  {
  }
  Hit hit(const Ray& worldRay, IntersectionMethod method, Acceleration acceleration, const std::vector<double>& iso,
    TraversalCounters* counters = nullptr) const
  {
    TraversalCounters local;
    const HitQuery query({ acceleration, &grid, &tree }, method, iso);
    return dispatchScalarType(view.type,
      [&](auto tag)
      {
        const TypedVolume<decltype(tag)> typed(view);
        return findFirstHit(typed, view.cells(), IndexRay(worldRay, view), query, counters ? *counters : local);
      });
  }
};

constexpr Acceleration AllAccelerations[] = { Acceleration::None, Acceleration::UniformGrid, Acceleration::KdTree };
} // namespace isokd::testing
