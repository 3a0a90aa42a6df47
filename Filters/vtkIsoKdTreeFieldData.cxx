// Field-data encoding of kD-trees (see the header for the layout).
#include "vtkIsoKdTreeFieldData.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkStringArray.h>
#include <vtkTypeUInt16Array.h>
#include <vtkTypeUInt32Array.h>
#include <vtkTypeUInt64Array.h>

#include <algorithm>
#include <cstring>

namespace isokd::vtk
{

void attachTree(vtkFieldData* fieldData, const KdTree& tree, const VolumeView& volume, const std::string& key)
{
  vtkNew<vtkTypeUInt16Array> nodes;
  nodes->SetName(NodesArrayName);
  nodes->SetNumberOfComponents(4);
  nodes->SetNumberOfTuples(vtkIdType(tree.nodes().size()));
  static_assert(sizeof(KdNode) == 4 * sizeof(std::uint16_t), "a node is four 16-bit words");
  std::memcpy(nodes->GetPointer(0), tree.nodes().data(), tree.nodes().size() * sizeof(KdNode));
  vtkNew<vtkTypeUInt32Array> far;
  far->SetName(FarOffsetsArrayName);
  far->SetNumberOfValues(vtkIdType(tree.farOffsets().size()));
  std::copy(tree.farOffsets().begin(), tree.farOffsets().end(), far->GetPointer(0));
  vtkNew<vtkDoubleArray> levels;
  levels->SetName(LevelsArrayName);
  levels->InsertNextValue(tree.levels().base());
  levels->InsertNextValue(tree.levels().step());
  vtkNew<vtkTypeUInt64Array> info;
  info->SetName(InfoArrayName);
  const std::uint64_t values[] = { FormatVersion, std::uint64_t(volume.dimensions[0]),
    std::uint64_t(volume.dimensions[1]), std::uint64_t(volume.dimensions[2]), std::uint64_t(volume.type),
    std::uint64_t(tree.leafSize()), std::uint64_t(tree.policy()), scalarFingerprint(volume) };
  info->SetNumberOfValues(vtkIdType(std::size(values)));
  for (vtkIdType n = 0; n < vtkIdType(std::size(values)); ++n)
  {
    info->SetValue(n, values[n]);
  }
  vtkNew<vtkStringArray> source;
  source->SetName(SourceArrayName);
  source->InsertNextValue(key);
  for (const char* name : { NodesArrayName, FarOffsetsArrayName, LevelsArrayName, InfoArrayName, SourceArrayName })
  {
    fieldData->RemoveArray(name);
  }
  fieldData->AddArray(nodes);
  fieldData->AddArray(far);
  fieldData->AddArray(levels);
  fieldData->AddArray(info);
  fieldData->AddArray(source);
}

std::unique_ptr<KdTree> findTree(vtkFieldData* fieldData, const VolumeView& volume, const std::string& key)
{
  if (!fieldData || !fieldData->GetAbstractArray(NodesArrayName))
  {
    return nullptr;
  }
  // The version first: trees of another format have other array types.
  auto* info = vtkTypeUInt64Array::SafeDownCast(fieldData->GetAbstractArray(InfoArrayName));
  if (info && info->GetNumberOfValues() > 0 && info->GetValue(0) != FormatVersion)
  {
    throw InvalidInput("the attached kD-tree has format version " + std::to_string(info->GetValue(0)) +
      ", this build reads version " + std::to_string(FormatVersion));
  }
  auto* nodes = vtkTypeUInt16Array::SafeDownCast(fieldData->GetAbstractArray(NodesArrayName));
  auto* far = vtkTypeUInt32Array::SafeDownCast(fieldData->GetAbstractArray(FarOffsetsArrayName));
  auto* levels = vtkDoubleArray::SafeDownCast(fieldData->GetAbstractArray(LevelsArrayName));
  auto* source = vtkStringArray::SafeDownCast(fieldData->GetAbstractArray(SourceArrayName));
  if (!nodes || nodes->GetNumberOfComponents() != 4 || !far || far->GetNumberOfComponents() != 1 || !levels ||
    levels->GetNumberOfValues() != 2 || !info || info->GetNumberOfValues() != 8 || !source ||
    source->GetNumberOfValues() != 1)
  {
    throw InvalidInput("the attached kD-tree arrays are incomplete or of the wrong type");
  }
  if (source->GetValue(0) != key)
  {
    throw InvalidInput("the attached kD-tree was built for array '" + source->GetValue(0) + "', not '" + key + "'");
  }
  for (int a = 0; a < 3; ++a)
  {
    if (info->GetValue(1 + a) != std::uint64_t(volume.dimensions[a]))
    {
      throw InvalidInput("the attached kD-tree was built for other image dimensions");
    }
  }
  if (info->GetValue(4) != std::uint64_t(volume.type) || info->GetValue(7) != scalarFingerprint(volume))
  {
    throw InvalidInput("the attached kD-tree was built from other scalar values (the data changed since)");
  }
  if (info->GetValue(6) > std::uint64_t(SplitPolicy::Hybrid))
  {
    throw InvalidInput("the attached kD-tree names an unknown split policy");
  }
  KdTree::Stored stored;
  stored.nodes.resize(std::size_t(nodes->GetNumberOfTuples()));
  std::memcpy(stored.nodes.data(), nodes->GetPointer(0), stored.nodes.size() * sizeof(KdNode));
  stored.farOffsets.assign(far->GetPointer(0), far->GetPointer(0) + far->GetNumberOfValues());
  stored.levels = ValueLevels(levels->GetValue(0), levels->GetValue(1));
  stored.leafSize = int(info->GetValue(5));
  stored.policy = SplitPolicy(info->GetValue(6));
  return std::make_unique<KdTree>(KdTree::fromStored(std::move(stored), volume.cells()));
}

} // namespace isokd::vtk
