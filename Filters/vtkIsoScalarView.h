// Core's VolumeView of a vtkImageData's point array: the type mapping, the chosen component
// of a multi-component array (copied out, the only copy ever made), and readable errors.
#pragma once

#include "IsoKDFiltersModule.h"

#include "isokd/Volume.h"

#include <glm/mat4x4.hpp>
#include <vtkSmartPointer.h>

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

/// Core's scalar type for a VTK data type; false for types Core does not handle.
ISOKDFILTERS_EXPORT bool scalarTypeOf(int vtkDataType, ScalarType& type);

/// The view of `array` (point data of `image`) or, on failure, an empty view and `error` set to
/// one readable line: no array, not point data, unsupported type, missing component, or a
/// volume Core cannot ray cast (fewer than 2 points on an axis, bad spacing).
ISOKDFILTERS_EXPORT ScalarView viewScalars(vtkImageData* image, vtkDataArray* array, int component, std::string& error);

/// From the view's axis-aligned frame (origin + spacing * index, where Core traces) to the
/// image's physical coordinates: its direction matrix D about its origin (VTK >= 9: point =
/// origin + D * spacing * index). The identity for the identity direction.
ISOKDFILTERS_EXPORT glm::dmat4 orientation(vtkImageData* image);
} // namespace isokd::vtk
