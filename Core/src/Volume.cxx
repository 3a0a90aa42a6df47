// Volume validation, scalar-type sizes and the value range of a volume.
#include "isokd/Volume.h"

#include "isokd/Threads.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace isokd
{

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
    if (!(std::abs(spacing[a]) >= MinSpacing && std::abs(spacing[a]) <= MaxSpacing))
    {
      std::ostringstream text;
      text << "volume spacing along "
           << "xyz"[a] << " is " << spacing[a] << "; its magnitude must lie in [" << MinSpacing << ", " << MaxSpacing
           << "]";
      throw InvalidInput(text.str());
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
