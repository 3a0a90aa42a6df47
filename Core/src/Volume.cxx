// Volume validation, scalar-type names and the value range of a volume.
#include "isokd/Volume.h"

#include "isokd/Threads.h"

#include <algorithm>
#include <limits>

namespace isokd
{

const char* scalarTypeName(ScalarType type)
{
  switch (type)
  {
    case ScalarType::Int8:
      return "int8";
    case ScalarType::UInt8:
      return "uint8";
    case ScalarType::Int16:
      return "int16";
    case ScalarType::UInt16:
      return "uint16";
    case ScalarType::Int32:
      return "int32";
    case ScalarType::UInt32:
      return "uint32";
    case ScalarType::Float32:
      return "float";
    case ScalarType::Float64:
      return "double";
  }
  return "unknown";
}

ScalarType parseScalarType(const std::string& name)
{
  for (ScalarType t : { ScalarType::Int8, ScalarType::UInt8, ScalarType::Int16, ScalarType::UInt16, ScalarType::Int32,
         ScalarType::UInt32, ScalarType::Float32, ScalarType::Float64 })
  {
    if (name == scalarTypeName(t))
    {
      return t;
    }
  }
  if (name == "float32")
  {
    return ScalarType::Float32;
  }
  if (name == "float64")
  {
    return ScalarType::Float64;
  }
  throw InvalidInput(
    "unknown scalar type '" + name + "' (expected int8, uint8, int16, uint16, int32, uint32, float or double)");
}

std::size_t scalarTypeSize(ScalarType type)
{
  return dispatchScalarType(type, [](auto tag) { return sizeof(tag); });
}

void VolumeView::validate() const
{
  for (int a = 0; a < 3; ++a)
  {
    if (dimensions[a] < 2)
    {
      throw InvalidInput("volume has " + std::to_string(dimensions[a]) + " point(s) along axis " + "xyz"[a] +
        "; ray casting needs at least 2 on every axis");
    }
    if (spacing[a] == 0.0 || !std::isfinite(spacing[a]))
    {
      throw InvalidInput("volume spacing along " + std::string(1, "xyz"[a]) + " is " + std::to_string(spacing[a]) +
        "; it must be non-zero and finite");
    }
    if (!std::isfinite(origin[a]))
    {
      throw InvalidInput("volume origin is not finite");
    }
  }
  if (scalars == nullptr)
  {
    throw InvalidInput("volume has no scalars");
  }
}

ValueRange computeValueRange(const VolumeView& volume, int threads)
{
  return dispatchScalarType(volume.type,
    [&](auto tag)
    {
      using T = decltype(tag);
      const T* data = static_cast<const T*>(volume.scalars);
      const std::int64_t n = volume.pointCount();
      double lo = std::numeric_limits<double>::infinity();
      double hi = -lo;
#pragma omp parallel for reduction(min : lo) reduction(max : hi) num_threads(resolveThreads(threads))
      for (std::int64_t i = 0; i < n; ++i)
      {
        const double v = double(data[i]);
        if (std::isfinite(v))
        {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      }
      ValueRange range;
      range.empty = !(lo <= hi);
      range.min = range.empty ? 0.0 : lo;
      range.max = range.empty ? 0.0 : hi;
      return range;
    });
}

} // namespace isokd
