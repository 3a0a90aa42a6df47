// Uniform macro-cell grid: the volume's cells grouped into bricks of edge `brickSize`, each
// storing the min/max of its finite voxels, so a ray skips bricks that cannot hold the
// iso-value. The simplest empty-space skipping structure; a baseline for the kD-trees.
#pragma once

#include "isokd/Statistics.h"
#include "isokd/ValueInterval.h"
#include "isokd/Volume.h"

#include <vector>

namespace isokd
{

class MacroCellGrid
{
public:
  MacroCellGrid() = default;
  /// Builds min/max per brick; throws InvalidInput on bad volumes or brickSize < 1. A brick
  /// size beyond the volume's largest extent is clamped to it (one brick on that axis).
  MacroCellGrid(const VolumeView& volume, int brickSize, int threads = 0);

  /// The brick edge in cells, after clamping.
  int brickSize() const { return brickSize_; }
  const CellIndex& bricks() const { return bricks_; }
  const ValueInterval& range(const CellIndex& brick) const
  {
    return ranges_[brick[0] + std::int64_t(bricks_[0]) * (brick[1] + std::int64_t(bricks_[1]) * brick[2])];
  }
  const BuildStatistics& statistics() const { return statistics_; }
  bool empty() const { return ranges_.empty(); }

private:
  int brickSize_ = 0;
  CellIndex bricks_{ 0, 0, 0 };
  std::vector<ValueInterval> ranges_;
  BuildStatistics statistics_;
};

} // namespace isokd
