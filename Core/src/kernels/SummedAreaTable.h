// 3-D summed-area table of the indicator "this cell can hold the iso-value" (its finite corner
// range contains it): the number of such cells in any box of cells in 8 lookups
// (inclusion-exclusion). The SAH kD-tree of Schilling (2009) uses it as the "surface area" of
// the iso-surface inside a node.
#pragma once

#include "isokd/Volume.h"

#include <cstdint>
#include <vector>

namespace isokd
{

class SummedAreaTable
{
public:
  SummedAreaTable() = default;
  /// Counts, for every cell, whether min(corners) <= iso <= max(corners) with finite corners.
  SummedAreaTable(const VolumeView& volume, double iso, int threads = 0);

  /// Cells of `box` whose corner range holds the iso-value.
  std::int64_t count(const CellBox& box) const
  {
    const std::int64_t sy = cells_[0] + 1, sz = sy * (cells_[1] + 1);
    const std::int64_t x0 = box.lo[0], x1 = box.hi[0];
    const std::int64_t y0 = box.lo[1] * sy, y1 = box.hi[1] * sy;
    const std::int64_t z0 = box.lo[2] * sz, z1 = box.hi[2] * sz;
    const std::uint32_t* s = sums_.data();
    return std::int64_t(s[x1 + y1 + z1]) - s[x0 + y1 + z1] - s[x1 + y0 + z1] - s[x1 + y1 + z0] + s[x0 + y0 + z1] +
      s[x0 + y1 + z0] + s[x1 + y0 + z0] - s[x0 + y0 + z0];
  }
  std::int64_t bytes() const { return std::int64_t(sums_.size() * sizeof(std::uint32_t)); }
  double seconds() const { return seconds_; }

private:
  CellIndex cells_{ 0, 0, 0 };
  std::vector<std::uint32_t> sums_; ///< (cx+1)(cy+1)(cz+1) prefix sums, zero on the low faces
  double seconds_ = 0.0;
};

} // namespace isokd
