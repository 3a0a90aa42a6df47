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
  const std::uint64_t scalars = scalarFingerprint(volume);
  const std::uint64_t values[] = { FormatVersion, std::uint64_t(volume.dimensions[0]),
    std::uint64_t(volume.dimensions[1]), std::uint64_t(volume.dimensions[2]), std::uint64_t(volume.type),
    std::uint64_t(tree.leafSize()), std::uint64_t(tree.policy()), scalars, storedTreeChecksum(tree.stored(), scalars) };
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

namespace
{
/// The values of an unsigned integer array of T's width, whichever class holds them: readers of
/// different VTK versions make e.g. vtkUnsignedLongArray, vtkUnsignedLongLongArray or
/// vtkTypeUInt64Array for the same "UInt64" array. False for any other array; `values` may be
/// null for an empty array.
template<class T>
bool unsignedValues(vtkAbstractArray* array, const T*& values)
{
  auto* data = vtkDataArray::SafeDownCast(array);
  if (!data || !data->HasStandardMemoryLayout() || data->GetDataTypeSize() != int(sizeof(T)))
  {
    return false;
  }
  switch (data->GetDataType())
  {
    case VTK_UNSIGNED_SHORT:
    case VTK_UNSIGNED_INT:
    case VTK_UNSIGNED_LONG:
    case VTK_UNSIGNED_LONG_LONG:
      values = static_cast<const T*>(data->GetVoidPointer(0));
      return true;
    default:
      return false;
  }
}
} // namespace

std::unique_ptr<KdTree> findTree(vtkFieldData* fieldData, const VolumeView& volume, const std::string& key)
{
  if (!fieldData || !fieldData->GetAbstractArray(NodesArrayName))
  {
    return nullptr;
  }
  // The version first: trees of another format have other array types.
  vtkAbstractArray* infoArray = fieldData->GetAbstractArray(InfoArrayName);
  const std::uint64_t* info = nullptr;
  const bool infoValid = unsignedValues(infoArray, info);
  if (infoValid && infoArray->GetNumberOfValues() > 0 && info[0] != FormatVersion)
  {
    throw InvalidInput("the attached kD-tree has format version " + std::to_string(info[0]) +
      ", this build reads version " + std::to_string(FormatVersion));
  }
  vtkAbstractArray* nodesArray = fieldData->GetAbstractArray(NodesArrayName);
  vtkAbstractArray* farArray = fieldData->GetAbstractArray(FarOffsetsArrayName);
  const std::uint16_t* nodes = nullptr;
  const std::uint32_t* far = nullptr;
  const bool nodesValid = unsignedValues(nodesArray, nodes), farValid = unsignedValues(farArray, far);
  auto* levels = vtkDoubleArray::SafeDownCast(fieldData->GetAbstractArray(LevelsArrayName));
  auto* source = vtkStringArray::SafeDownCast(fieldData->GetAbstractArray(SourceArrayName));
  if (!nodesValid || nodesArray->GetNumberOfComponents() != 4 || !farValid || farArray->GetNumberOfComponents() != 1 ||
    !levels || levels->GetNumberOfValues() != 2 || !infoValid || infoArray->GetNumberOfValues() != InfoValues ||
    !source || source->GetNumberOfValues() != 1)
  {
    throw InvalidInput("the attached kD-tree arrays are incomplete or of the wrong type");
  }
  if (source->GetValue(0) != key)
  {
    throw InvalidInput("the attached kD-tree was built for array '" + source->GetValue(0) + "', not '" + key + "'");
  }
  for (int a = 0; a < 3; ++a)
  {
    if (info[1 + a] != std::uint64_t(volume.dimensions[a]))
    {
      throw InvalidInput("the attached kD-tree was built for other image dimensions");
    }
  }
  const std::uint64_t scalars = scalarFingerprint(volume);
  if (info[4] != std::uint64_t(volume.type) || info[7] != scalars)
  {
    throw InvalidInput("the attached kD-tree was built from other scalar values (the data changed since)");
  }
  if (info[6] > std::uint64_t(SplitPolicy::Hybrid))
  {
    throw InvalidInput("the attached kD-tree names an unknown split policy");
  }
  KdTree::Stored stored;
  stored.nodes.resize(std::size_t(nodesArray->GetNumberOfTuples()));
  if (!stored.nodes.empty())
  {
    std::memcpy(stored.nodes.data(), nodes, stored.nodes.size() * sizeof(KdNode));
  }
  if (farArray->GetNumberOfValues() > 0)
  {
    stored.farOffsets.assign(far, far + farArray->GetNumberOfValues());
  }
  stored.levels = ValueLevels(levels->GetValue(0), levels->GetValue(1));
  stored.leafSize = int(info[5]);
  stored.policy = SplitPolicy(info[6]);
  if (storedTreeChecksum(stored, scalars) != info[8])
  {
    throw InvalidInput("the attached kD-tree's arrays do not match their checksum (changed since the tree was built)");
  }
  return std::make_unique<KdTree>(KdTree::fromStored(std::move(stored), volume.cells()));
}

} // namespace isokd::vtk
