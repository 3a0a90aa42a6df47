// The structure vtkIsoRayCastMapper traces: the kD-tree that vtkIsoKdTreeFilter attached to the
// input, parsed and checked once, else the mapper's own tree or grid, rebuilt only when the
// input, its scalars or the structure's size change. Not wrapped (it speaks Core types).
#pragma once

#include "vtkIsoScalarView.h"

#include "isokd/CellMaskCache.h"
#include "isokd/KdTree.h"
#include "isokd/MacroCellGrid.h"
#include "isokd/Types.h"

#include "vtkType.h"

#include <functional>
#include <memory>
#include <string>

class vtkAbstractArray;
class vtkDataArray;
class vtkImageData;

namespace isokd::vtk
{
class StructureCache
{
public:
  /// What the mapper asks for (its properties of the same names).
  struct Request
  {
    Acceleration acceleration;
    int leafSize;
    int gridCellSize;
    int threads;
  };

  /// The structure for a frame of `input` (its `scalars`, viewed as `view`). An attached tree
  /// that does not belong (other array, stale scalars, corrupt) is refused with one line to
  /// `warn`, once until it changes; the mapper then builds its own. Throws InvalidInput when a
  /// structure cannot be built.
  Accelerator get(vtkImageData* input, vtkDataArray* scalars, const ScalarView& view, const Request& request,
    const std::function<void(const std::string&)>& warn);

  /// Whether the last get() used the input's attached tree.
  bool usedAttachedTree() const { return usedAttached_; }
  /// Trees built so far by this cache (not counting attached ones).
  int treeBuilds() const { return treeBuilds_; }

private:
  const KdTree* tree(vtkImageData* input, const ScalarView& view, vtkMTimeType time, const Request& request,
    const std::function<void(const std::string&)>& warn);

  // The tree in use: attached (AttachedNodes set) or our own (TreeTime set).
  std::unique_ptr<KdTree> tree_;
  vtkMTimeType treeTime_ = 0;
  std::string treeKey_;
  int treeLeafSize_ = 0;
  vtkAbstractArray* attachedNodes_ = nullptr;
  vtkMTimeType attachedTime_ = 0;
  // An attached tree refused once is not looked at (nor warned about) again until it changes.
  vtkAbstractArray* refusedNodes_ = nullptr;
  vtkMTimeType refusedTime_ = 0;
  std::string refusedKey_;
  // The tree's cell masks for the frames' iso-values, forgotten when the input changes.
  CellMaskCache cellMasks_;
  vtkMTimeType maskTime_ = 0;
  std::unique_ptr<MacroCellGrid> grid_;
  vtkMTimeType gridTime_ = 0;
  int gridCellSize_ = 0;
  bool usedAttached_ = false;
  int treeBuilds_ = 0;
};
} // namespace isokd::vtk
