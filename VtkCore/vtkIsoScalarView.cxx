// vtkImageData point arrays as Core volume views.
#include "vtkIsoScalarView.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkPointData.h>

#include <utility>

namespace isokd::vtk
{

namespace
{
/// VTK's data types and Core's scalar types, one pair each way; VTK_CHAR, last, is read as int8.
constexpr std::pair<int, ScalarType> TypePairs[] = { { VTK_SIGNED_CHAR, ScalarType::Int8 },
  { VTK_UNSIGNED_CHAR, ScalarType::UInt8 }, { VTK_SHORT, ScalarType::Int16 },
  { VTK_UNSIGNED_SHORT, ScalarType::UInt16 }, { VTK_INT, ScalarType::Int32 }, { VTK_UNSIGNED_INT, ScalarType::UInt32 },
  { VTK_FLOAT, ScalarType::Float32 }, { VTK_DOUBLE, ScalarType::Float64 }, { VTK_CHAR, ScalarType::Int8 } };
} // namespace

std::optional<ScalarType> scalarTypeOf(int vtkDataType)
{
  for (const auto& [vtkType, type] : TypePairs)
  {
    if (vtkType == vtkDataType)
    {
      return type;
    }
  }
  return std::nullopt;
}

int vtkTypeOf(ScalarType type)
{
  for (const auto& [vtkType, coreType] : TypePairs)
  {
    if (coreType == type)
    {
      return vtkType; // the first pair: VTK_SIGNED_CHAR for int8
    }
  }
  return VTK_VOID;
}

vtkDataArray* defaultPointScalars(vtkImageData* image)
{
  vtkPointData* points = image->GetPointData();
  return points->GetScalars() ? points->GetScalars() : points->GetArray(0);
}

ScalarView viewScalars(vtkImageData* image, vtkDataArray* array, int component)
{
  ScalarView result;
  if (!array)
  {
    throw InvalidInput(
      "no point scalars to use: the input has no active point scalars or no point array of the requested name");
  }
  const std::string name = array->GetName() ? array->GetName() : "";
  if (image->GetPointData()->GetAbstractArray(name.c_str()) != array && image->GetPointData()->GetScalars() != array)
  {
    throw InvalidInput("array '" + name + "' is not point data: the iso-surface needs point scalars");
  }
  const std::optional<ScalarType> type = scalarTypeOf(array->GetDataType());
  if (!type)
  {
    throw InvalidInput("array '" + name + "' has type " + array->GetDataTypeAsString() +
      "; supported: (un)signed char, (unsigned) short, (unsigned) int, float, double");
  }
  if (component < 0 || component >= array->GetNumberOfComponents())
  {
    throw InvalidInput("array '" + name + "' has " + std::to_string(array->GetNumberOfComponents()) +
      " component(s); component " + std::to_string(component) + " does not exist");
  }
  vtkDataArray* single = array;
  if (array->GetNumberOfComponents() > 1)
  {
    result.component = vtkSmartPointer<vtkDataArray>::Take(array->NewInstance());
    result.component->SetNumberOfComponents(1);
    result.component->SetNumberOfTuples(array->GetNumberOfTuples());
    result.component->CopyComponent(0, array, component);
    single = result.component;
  }
  int dims[3];
  image->GetDimensions(dims);
  const double* spacing = image->GetSpacing();
  const double* origin = image->GetOrigin();
  const int* extent = image->GetExtent();
  VolumeView& v = result.view;
  v.scalars = single->GetVoidPointer(0);
  v.type = *type;
  v.dimensions = { dims[0], dims[1], dims[2] };
  for (int a = 0; a < 3; ++a)
  {
    v.spacing[a] = spacing[a];
    v.origin[a] = origin[a] + extent[2 * a] * spacing[a];
  }
  if (array->GetNumberOfTuples() != image->GetNumberOfPoints())
  {
    throw InvalidInput("array '" + name + "' has " + std::to_string(array->GetNumberOfTuples()) + " values for " +
      std::to_string(image->GetNumberOfPoints()) + " points");
  }
  v.validate();
  result.key = component == 0 ? name : name + ":" + std::to_string(component);
  return result;
}

glm::dmat4 orientation(vtkImageData* image)
{
  glm::dmat4 m(1.0);
  vtkMatrix3x3* direction = image->GetDirectionMatrix();
  if (direction->IsIdentity())
  {
    return m;
  }
  const double* origin = image->GetOrigin();
  for (int row = 0; row < 3; ++row)
  {
    double moved = origin[row];
    for (int column = 0; column < 3; ++column)
    {
      m[column][row] = direction->GetElement(row, column);
      moved -= direction->GetElement(row, column) * origin[column];
    }
    m[3][row] = moved; // q -> D (q - origin) + origin
  }
  return m;
}

} // namespace isokd::vtk
