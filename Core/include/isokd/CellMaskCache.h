// The cell masks of a kD-tree's 4x4x4-cell blocks for one set of iso-values (which cells may
// hold the surface), kept between frames. The masks depend on the iso-values, so they are not
// part of the tree: whoever renders a sequence of frames (vtkIsoRayCastMapper's structure
// cache, the CLI's render loop) owns one cache and passes it in Accelerator::cellMasks; frames
// of the same tree, scalars and iso-values then share the masks filled so far.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace isokd
{

class CellBlockMasks;
class KdTree;

class CellMaskCache
{
public:
  CellMaskCache();
  ~CellMaskCache();
  CellMaskCache(const CellMaskCache&) = delete;
  CellMaskCache& operator=(const CellMaskCache&) = delete;

  /// The masks for `tree` over `scalars` (the data the tree was built from) and these
  /// iso-values: the ones kept when all three are those of the last call, else new, empty
  /// masks that replace them. Thread-safe; the masks fill lazily as frames meet their blocks.
  std::shared_ptr<CellBlockMasks> masksFor(
    const KdTree& tree, const void* scalars, const std::vector<double>& isoValues);

  /// Forgets the masks: for scalars changed in place under the same tree.
  void clear();

private:
  std::mutex mutex_;
  std::uint64_t treeId_ = 0;
  const void* scalars_ = nullptr;
  std::vector<double> isoValues_;
  std::shared_ptr<CellBlockMasks> masks_;
};

} // namespace isokd
