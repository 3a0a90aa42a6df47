// Volume: a non-owning view of a regular scalar grid (dimensions, spacing, origin and a
// pointer to point scalars of one of eight types), plus the one-per-render dispatch from the
// runtime scalar type to typed, inlined voxel access. Nothing here copies the scalars.
#pragma once

#include "isokd/EnumNames.h"
#include "isokd/InvalidInput.h"

#include <glm/common.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace isokd
{

enum class ScalarType
{
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Float32,
  Float64
};

template<>
struct EnumTable<ScalarType>
{
  static constexpr const char* kind = "scalar type";
  static constexpr EnumEntry<ScalarType> entries[] = { { ScalarType::Int8, "int8", "int8" },
    { ScalarType::UInt8, "uint8", "uint8" }, { ScalarType::Int16, "int16", "int16" },
    { ScalarType::UInt16, "uint16", "uint16" }, { ScalarType::Int32, "int32", "int32" },
    { ScalarType::UInt32, "uint32", "uint32" }, { ScalarType::Float32, "float", "float" },
    { ScalarType::Float64, "double", "double" }, { ScalarType::Float32, "float32", "float" },
    { ScalarType::Float64, "float64", "double" } };
};
std::size_t scalarTypeSize(ScalarType type);

/// Calls `f(T{})` with the C++ type of `type`: the whole typed algorithm is instantiated
/// once per scalar type and selected once per call, never per voxel.
template<class Function>
decltype(auto) dispatchScalarType(ScalarType type, Function&& f)
{
  switch (type)
  {
    case ScalarType::Int8:
      return f(std::int8_t{});
    case ScalarType::UInt8:
      return f(std::uint8_t{});
    case ScalarType::Int16:
      return f(std::int16_t{});
    case ScalarType::UInt16:
      return f(std::uint16_t{});
    case ScalarType::Int32:
      return f(std::int32_t{});
    case ScalarType::UInt32:
      return f(std::uint32_t{});
    case ScalarType::Float32:
      return f(float{});
    case ScalarType::Float64:
      return f(double{});
  }
  throw InvalidInput("unknown scalar type");
}

/// Corner n (0..7) of the box [lo, hi]: bit 0 picks hi.x, bit 1 hi.y, bit 2 hi.z.
inline glm::dvec3 boxCorner(const glm::dvec3& lo, const glm::dvec3& hi, int n)
{
  return { (n & 1) ? hi.x : lo.x, (n & 2) ? hi.y : lo.y, (n & 4) ? hi.z : lo.z };
}

/// Integer cell coordinates and boxes of cells, [lo, hi) on each axis.
using CellIndex = std::array<int, 3>;
struct CellBox
{
  CellIndex lo{ 0, 0, 0 };
  CellIndex hi{ 0, 0, 0 };
  int extent(int axis) const { return hi[axis] - lo[axis]; }
  std::int64_t cellCount() const { return std::int64_t(extent(0)) * extent(1) * extent(2); }
  int largestAxis() const
  {
    int axis = extent(1) > extent(0) ? 1 : 0;
    return extent(2) > extent(axis) ? 2 : axis;
  }
};

/// The magnitudes of spacing a volume may have: within them every frame's arithmetic (ray
/// parameters, their squares, gradients over spacing) stays in double range; beyond them a
/// frame would under- or overflow into a blank image, so validate() refuses such volumes.
constexpr double MinSpacing = 1e-100, MaxSpacing = 1e100;

/// A regular grid of point scalars, x fastest. World position of point (i,j,k) is
/// origin + (i,j,k) * spacing; cell (i,j,k) spans points (i..i+1, j..j+1, k..k+1).
struct VolumeView
{
  const void* scalars = nullptr;
  ScalarType type = ScalarType::Float32;
  std::array<int, 3> dimensions{ 0, 0, 0 };
  glm::dvec3 spacing{ 1.0 };
  glm::dvec3 origin{ 0.0 };

  std::int64_t pointCount() const { return std::int64_t(dimensions[0]) * dimensions[1] * dimensions[2]; }
  std::size_t byteSize() const { return std::size_t(pointCount()) * scalarTypeSize(type); }
  CellBox cells() const { return { { 0, 0, 0 }, { dimensions[0] - 1, dimensions[1] - 1, dimensions[2] - 1 } }; }
  /// The world box of the points (a negative spacing, legal in VTK, runs an axis backwards from
  /// the origin: the origin is then that axis's maximum).
  glm::dvec3 boundsMin() const { return glm::min(origin, farCorner()); }
  glm::dvec3 boundsMax() const { return glm::max(origin, farCorner()); }
  /// World position of the last point, (dimensions - 1) steps of spacing from the origin.
  glm::dvec3 farCorner() const
  {
    return origin + glm::dvec3(dimensions[0] - 1, dimensions[1] - 1, dimensions[2] - 1) * spacing;
  }
  /// Throws InvalidInput with a readable message for a volume that cannot be ray cast:
  /// no scalars, fewer than 2 points on an axis, zero or non-finite spacing.
  void validate() const;
};

/// Minimum and maximum of the finite scalars (NaN and infinities are holes in the data).
struct ValueRange
{
  double min = 0.0;
  double max = 0.0;
  bool empty = true;
  double width() const { return empty ? 0.0 : max - min; }
};
ValueRange computeValueRange(const VolumeView& volume, int threads = 0);

/// Typed access to a VolumeView; all hot loops are written against this.
template<class T>
struct TypedVolume
{
  const T* data;
  int nx, ny, nz;
  std::int64_t strideY, strideZ;

  explicit TypedVolume(const VolumeView& v)
    : data(static_cast<const T*>(v.scalars))
    , nx(v.dimensions[0])
    , ny(v.dimensions[1])
    , nz(v.dimensions[2])
    , strideY(v.dimensions[0])
    , strideZ(std::int64_t(v.dimensions[0]) * v.dimensions[1])
  {
  }
  std::int64_t index(int i, int j, int k) const { return i + j * strideY + k * strideZ; }
  double value(int i, int j, int k) const { return double(data[index(i, j, k)]); }

  /// The eight corners of cell (i,j,k); corner (a,b,c) ∈ {0,1}³ lands in c[a + 2b + 4c].
  void loadCorners(int i, int j, int k, double c[8]) const
  {
    const T* p = data + index(i, j, k);
    c[0] = double(p[0]);
    c[1] = double(p[1]);
    c[2] = double(p[strideY]);
    c[3] = double(p[strideY + 1]);
    c[4] = double(p[strideZ]);
    c[5] = double(p[strideZ + 1]);
    c[6] = double(p[strideZ + strideY]);
    c[7] = double(p[strideZ + strideY + 1]);
  }
};

/// True when the eight values are finite and their range [min, max] holds `iso`.
/// A trilinear cell can only take values inside its corner range, so this is exact culling.
struct CornerRange
{
  double min, max;
  bool finite;
};
inline CornerRange cornerRange(const double c[8])
{
  // x - x is 0 for every finite x (it cannot overflow, unlike a sum of the values) and NaN for
  // NaN and the infinities, so the sum of the differences is 0 exactly when all are finite.
  double lo = c[0], hi = c[0], holes = c[0] - c[0];
  for (int n = 1; n < 8; ++n)
  {
    lo = c[n] < lo ? c[n] : lo;
    hi = c[n] > hi ? c[n] : hi;
    holes += c[n] - c[n];
  }
  return { lo, hi, holes == 0.0 };
}

} // namespace isokd
