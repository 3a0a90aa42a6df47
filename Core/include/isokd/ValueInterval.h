// Value intervals of acceleration-structure nodes: float min/max rounded outwards so culling
// with them is conservative, and the typed scan that computes them over a box of cells.
#pragma once

#include "isokd/Volume.h"

#include <cmath>
#include <limits>
#include <type_traits>

namespace isokd
{

struct ValueInterval
{
  float min, max;
  /// Whether any of the iso-values lies in [min, max].
  bool containsAny(const double* iso, int count) const
  {
    for (int n = 0; n < count; ++n)
    {
      if (min <= iso[n] && iso[n] <= max)
      {
        return true;
      }
    }
    return false;
  }
  bool empty() const { return !(min <= max); }
};

/// Conservative float interval of a double range: min rounded down, max rounded up, so that
/// culling with float node ranges never rejects a cell whose exact range holds the iso-value.
inline ValueInterval conservativeInterval(double lo, double hi)
{
  constexpr float inf = std::numeric_limits<float>::infinity();
  if (!(lo <= hi))
  {
    return { inf, -inf }; // empty: no iso-value satisfies min <= iso <= max
  }
  float flo = float(lo), fhi = float(hi);
  if (double(flo) > lo)
  {
    flo = std::nextafter(flo, -inf);
  }
  if (double(fhi) < hi)
  {
    fhi = std::nextafter(fhi, inf);
  }
  return { flo, fhi };
}

inline ValueInterval merge(const ValueInterval& a, const ValueInterval& b)
{
  return { a.min < b.min ? a.min : b.min, a.max > b.max ? a.max : b.max };
}

/// Range of the finite point values covering the cells of `box` (points lo..hi inclusive).
template<class T>
ValueInterval pointRange(const TypedVolume<T>& v, const CellBox& box)
{
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int k = box.lo[2]; k <= box.hi[2]; ++k)
  {
    for (int j = box.lo[1]; j <= box.hi[1]; ++j)
    {
      const T* row = v.data + v.index(0, j, k);
      for (int i = box.lo[0]; i <= box.hi[0]; ++i)
      {
        const double x = double(row[i]);
        if constexpr (std::is_floating_point_v<T>)
        {
          if (!std::isfinite(x))
          {
            continue;
          }
        }
        lo = x < lo ? x : lo;
        hi = x > hi ? x : hi;
      }
    }
  }
  return conservativeInterval(lo, hi);
}

} // namespace isokd
