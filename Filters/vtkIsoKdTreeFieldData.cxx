// Field-data encoding of kD-trees (see the header for the layout).
#include "vtkIsoKdTreeFieldData.h"

#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkStringArray.h>
#include <vtkTypeUInt32Array.h>
#include <vtkTypeUInt64Array.h>

#include <cstring>

namespace isokd::vtk
{

void attachTree(vtkFieldData* fieldData, const KdTree& tree, const VolumeView& volume, const std::string& key)
{
  vtkNew<vtkTypeUInt32Array> nodes;
  nodes->SetName(NodesArrayName);
  nodes->SetNumberOfComponents(4);
  nodes->SetNumberOfTuples(vtkIdType(tree.nodes().size()));
  static_assert(sizeof(KdNode) == 4 * sizeof(std::uint32_t), "a node is four 32-bit words");
  std::memcpy(nodes->GetPointer(0), tree.nodes().data(), tree.nodes().size() * sizeof(KdNode));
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
  fieldData->RemoveArray(NodesArrayName);
  fieldData->RemoveArray(InfoArrayName);
  fieldData->RemoveArray(SourceArrayName);
  fieldData->AddArray(nodes);
  fieldData->AddArray(info);
  fieldData->AddArray(source);
}

std::unique_ptr<KdTree> findTree(vtkFieldData* fieldData, const VolumeView& volume, const std::string& key)
{
  if (!fieldData || !fieldData->GetAbstractArray(NodesArrayName))
  {
    return nullptr;
  }
  auto* nodes = vtkTypeUInt32Array::SafeDownCast(fieldData->GetAbstractArray(NodesArrayName));
  auto* info = vtkTypeUInt64Array::SafeDownCast(fieldData->GetAbstractArray(InfoArrayName));
  auto* source = vtkStringArray::SafeDownCast(fieldData->GetAbstractArray(SourceArrayName));
  if (!nodes || nodes->GetNumberOfComponents() != 4 || !info || info->GetNumberOfValues() != 8 || !source ||
    source->GetNumberOfValues() != 1)
  {
    throw InvalidInput("the attached kD-tree arrays are incomplete or of the wrong type");
  }
  if (info->GetValue(0) != FormatVersion)
  {
    throw InvalidInput("the attached kD-tree has format version " + std::to_string(info->GetValue(0)) +
      ", this build reads version " + std::to_string(FormatVersion));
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
  std::vector<KdNode> stored(std::size_t(nodes->GetNumberOfTuples()));
  std::memcpy(stored.data(), nodes->GetPointer(0), stored.size() * sizeof(KdNode));
  if (info->GetValue(6) > std::uint64_t(SplitPolicy::Hybrid))
  {
    throw InvalidInput("the attached kD-tree names an unknown split policy");
  }
  return std::make_unique<KdTree>(
    KdTree::fromNodes(std::move(stored), volume.cells(), int(info->GetValue(5)), SplitPolicy(info->GetValue(6))));
}

} // namespace isokd::vtk
