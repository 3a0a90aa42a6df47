#include "vtkIsoStructureCache.h"

#include "vtkIsoKdTreeFieldData.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"

#include <algorithm>

namespace isokd::vtk
{

Accelerator StructureCache::get(vtkImageData* input, vtkDataArray* scalars, const ScalarView& view,
  const Request& request, const std::function<void(const std::string&)>& warn)
{
  usedAttached_ = false;
  const vtkMTimeType time = std::max(input->GetMTime(), scalars->GetMTime());
  Accelerator accelerator{ request.acceleration, nullptr, nullptr, nullptr };
  if (request.acceleration == Acceleration::KdTree)
  {
    accelerator.tree = tree(input, view, time, request, warn);
    if (maskTime_ != time)
    {
      cellMasks_.clear(); // scalars changed in place keep their pointer: their masks go
      maskTime_ = time;
    }
    accelerator.cellMasks = &cellMasks_;
  }
  else if (request.acceleration == Acceleration::UniformGrid)
  {
    if (!grid_ || gridTime_ != time || gridCellSize_ != request.gridCellSize)
    {
      grid_ = std::make_unique<MacroCellGrid>(view.view, request.gridCellSize, request.threads);
      gridTime_ = time;
      gridCellSize_ = request.gridCellSize;
    }
    accelerator.grid = grid_.get();
  }
  return accelerator;
}

const KdTree* StructureCache::tree(vtkImageData* input, const ScalarView& view, vtkMTimeType time,
  const Request& request, const std::function<void(const std::string&)>& warn)
{
  vtkFieldData* fieldData = input->GetFieldData();
  vtkAbstractArray* nodes = fieldData ? fieldData->GetAbstractArray(NodesArrayName) : nullptr;
  const vtkMTimeType attachedTime = nodes ? std::max({ nodes->GetMTime(), fieldData->GetMTime(), time }) : 0;
  if (nodes && tree_ && attachedNodes_ == nodes && attachedTime_ == attachedTime && treeKey_ == view.key)
  {
    usedAttached_ = true; // parsed and checked in an earlier frame
    return tree_.get();
  }
  const bool refusedBefore = nodes == refusedNodes_ && attachedTime == refusedTime_ && view.key == refusedKey_;
  if (nodes && !refusedBefore)
  {
    try
    {
      if (std::unique_ptr<KdTree> attached = findTree(fieldData, view.view, view.key))
      {
        tree_ = std::move(attached);
        treeTime_ = 0; // not ours: rebuilt if it goes away
        treeKey_ = view.key;
        attachedNodes_ = nodes;
        attachedTime_ = attachedTime;
        usedAttached_ = true;
        return tree_.get();
      }
    }
    catch (const InvalidInput& e)
    {
      warn(std::string("ignoring the attached kD-tree: ") + e.what());
      refusedNodes_ = nodes;
      refusedTime_ = attachedTime;
      refusedKey_ = view.key;
    }
  }
  if (!tree_ || treeTime_ != time || treeKey_ != view.key || treeLeafSize_ != request.leafSize)
  {
    KdTreeOptions options;
    options.leafSize = request.leafSize;
    options.threads = request.threads;
    tree_ = std::make_unique<KdTree>(view.view, options);
    treeTime_ = time;
    treeKey_ = view.key;
    treeLeafSize_ = request.leafSize;
    attachedNodes_ = nullptr;
    ++treeBuilds_;
  }
  return tree_.get();
}

} // namespace isokd::vtk
