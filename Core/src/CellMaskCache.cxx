#include "isokd/CellMaskCache.h"

#include "isokd/KdTree.h"
#include "kernels/LeafCells.h"

namespace isokd
{

CellMaskCache::CellMaskCache() = default;
CellMaskCache::~CellMaskCache() = default;

std::shared_ptr<CellBlockMasks> CellMaskCache::masksFor(
  const KdTree& tree, const void* scalars, const std::vector<double>& isoValues)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!masks_ || treeId_ != tree.id() || scalars_ != scalars || isoValues_ != isoValues)
  {
    masks_ = std::make_shared<CellBlockMasks>(tree.rootBox());
    treeId_ = tree.id();
    scalars_ = scalars;
    isoValues_ = isoValues;
  }
  return masks_;
}

void CellMaskCache::clear()
{
  std::lock_guard<std::mutex> lock(mutex_);
  masks_.reset();
  scalars_ = nullptr;
  isoValues_.clear();
}

} // namespace isokd
