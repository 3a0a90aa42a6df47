// The kD-tree as field data of a vtkImageData, so it survives shallow copies, pass-through
// filters, .vti files and ParaView's client-server transfer:
//   IsoKD.KdTree.Nodes       vtkTypeUInt16Array, 4 components per node (the 8-byte KdNode: low
//                            and high value level, axis and split, right-child link)
//   IsoKD.KdTree.FarOffsets  vtkTypeUInt32Array: right-child offsets too large for a link
//   IsoKD.KdTree.Levels      vtkDoubleArray: base and step of the value levels
//   IsoKD.KdTree.Info        vtkTypeUInt64Array: format version, dimensions x/y/z, scalar type,
//                            leaf size, split policy, fingerprint of the scalars it was built from,
//                            checksum of the tree's own arrays and that fingerprint
//   IsoKD.KdTree.Array       vtkStringArray: the point array (and component) it was built for
// Readers check every field, so a stale or foreign tree is refused instead of misused.
#pragma once

#include "IsoKDVtkCoreModule.h"

#include "isokd/KdTree.h"

#include <vtkType.h>

#include <memory>
#include <string>

class vtkFieldData;

namespace isokd::vtk
{
constexpr const char* NodesArrayName = "IsoKD.KdTree.Nodes";
constexpr const char* FarOffsetsArrayName = "IsoKD.KdTree.FarOffsets";
constexpr const char* LevelsArrayName = "IsoKD.KdTree.Levels";
constexpr const char* InfoArrayName = "IsoKD.KdTree.Info";
constexpr const char* SourceArrayName = "IsoKD.KdTree.Array";
constexpr std::uint64_t FormatVersion = 3;
constexpr vtkIdType InfoValues = 9;

/// Adds (replaces) the tree arrays in `fieldData`.
ISOKDVTKCORE_EXPORT void attachTree(
  vtkFieldData* fieldData, const KdTree& tree, const VolumeView& volume, const std::string& arrayKey);

/// The tree stored in `fieldData` when there is one for exactly this volume and array; nullptr
/// when there is none. Throws InvalidInput when one is present but does not belong (other
/// dimensions, array, scalars or format version), fails its checksum or is corrupt; the message
/// says which.
ISOKDVTKCORE_EXPORT std::unique_ptr<KdTree> findTree(
  vtkFieldData* fieldData, const VolumeView& volume, const std::string& arrayKey);
} // namespace isokd::vtk
