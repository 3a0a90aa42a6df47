// Value intervals of acceleration-structure nodes: float min/max rounded outwards so culling
// with them is conservative, the typed scan that computes them over a box of cells, and the
// 16-bit value levels the kD-tree stores them in.
#pragma once

#include "isokd/Volume.h"

#include <cmath>
#include <cstdint>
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

/// The levels a node's [low, high] must span to possibly hold one iso-value.
struct LevelQuery
{
  std::int32_t low, high;
};

/// 16-bit levels of a volume's value range: level(v) = (v - base) / step. A node stores
/// floor(level(min)) and ceil(level(max)); an iso-value asks for floor(level(iso)) and
/// ceil(level(iso)). The same (monotonic) level function on both sides makes culling
/// conservative; integer data with max - min <= 65535 (every 8- and 16-bit volume, the full
/// 0..65535 span included) gets step 1, so its levels are the
/// values themselves and culling is exact.
class ValueLevels
{
public:
  static constexpr int MaxLevel = 65535;

  ValueLevels() = default;
  ValueLevels(double base, double step)
    : base_(base)
    , step_(step)
  {
  }
  /// Levels covering `range` (the root's): exact for `integral` data of a small enough span.
  static ValueLevels forRange(const ValueInterval& range, bool integral)
  {
    if (range.empty())
    {
      return {};
    }
    const double lo = range.min, hi = range.max;
    if (!std::isfinite(lo) || !std::isfinite(hi))
    {
      // Doubles beyond the float range: an infinite step puts every value on level 0, so
      // culling by value is off (still correct) for such a volume.
      return { 0.0, std::numeric_limits<double>::infinity() };
    }
    if (integral && hi - lo <= MaxLevel)
    {
      return { lo, 1.0 };
    }
    // Leave headroom below MaxLevel so rounding never pushes the maximum past the last level.
    const double step = (hi - lo) / (MaxLevel - 512);
    return { lo, step > 0.0 ? step : 1.0 };
  }
  double base() const { return base_; }
  double step() const { return step_; }
  bool valid() const { return std::isfinite(base_) && step_ > 0.0; }

  std::uint16_t floorLevel(double v) const { return clampLevel(std::floor(level(v))); }
  std::uint16_t ceilLevel(double v) const { return clampLevel(std::ceil(level(v))); }
  /// Outside [0, MaxLevel] (or NaN) the query matches no node.
  LevelQuery query(double iso) const
  {
    const double l = level(iso);
    if (!(l >= 0.0))
    {
      return { -1, -1 };
    }
    if (!(l <= MaxLevel))
    {
      return { MaxLevel + 1, MaxLevel + 1 };
    }
    return { std::int32_t(std::floor(l)), std::int32_t(std::ceil(l)) };
  }

private:
  double level(double v) const { return (v - base_) / step_; }
  static std::uint16_t clampLevel(double l)
  {
    if (!(l > 0.0)) // also NaN: (+-inf) / inf
    {
      return 0;
    }
    return std::uint16_t(l >= MaxLevel ? double(MaxLevel) : l);
  }

  double base_ = 0.0;
  double step_ = 1.0;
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
