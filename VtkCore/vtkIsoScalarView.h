// Core's VolumeView of a vtkImageData's point array: the type maps between VTK and Core, the
// array a pipeline uses when none is chosen, the chosen component of a multi-component array
// (copied out, the only copy ever made), and the image's direction matrix. Bad input throws
// isokd::InvalidInput with one readable line; the VTK classes turn it into vtkErrorMacro.
#pragma once

#include "IsoKDVtkCoreModule.h"

#include "isokd/Volume.h"

#include <glm/mat4x4.hpp>
#include <vtkSmartPointer.h>

#include <optional>
#include <string>

class vtkDataArray;
class vtkImageData;

namespace isokd::vtk
{
struct ScalarView
{
  VolumeView view;
  std::string key;                         ///< array name, ":component" when not 0 (vtkIsoKdTreeFieldData)
  vtkSmartPointer<vtkDataArray> component; ///< owns the copied component of a multi-component array
};

/// Core's scalar type for a VTK data type; nothing for types Core does not handle.
ISOKDVTKCORE_EXPORT std::optional<ScalarType> scalarTypeOf(int vtkDataType);
/// The VTK data type of a Core scalar type.
ISOKDVTKCORE_EXPORT int vtkTypeOf(ScalarType type);

/// The point array used when none is chosen: the active point scalars, else the first point
/// array (as VTK's volume mappers); nullptr when the image has no point array.
ISOKDVTKCORE_EXPORT vtkDataArray* defaultPointScalars(vtkImageData* image);

/// The view of `array` (point data of `image`). Throws InvalidInput for no array, an array
/// that is not point data, an unsupported type, a missing component, or a volume Core cannot
/// ray cast (fewer than 2 points on an axis, bad spacing).
ISOKDVTKCORE_EXPORT ScalarView viewScalars(vtkImageData* image, vtkDataArray* array, int component);

/// From the view's axis-aligned frame (origin + spacing * index, where Core traces) to the
/// image's physical coordinates: its direction matrix D about its origin (VTK >= 9: point =
/// origin + D * spacing * index). The identity for the identity direction.
ISOKDVTKCORE_EXPORT glm::dmat4 orientation(vtkImageData* image);
} // namespace isokd::vtk
