// vtkImageData point arrays as Core volume views.
#include "vtkIsoScalarView.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkPointData.h>

namespace isokd::vtk
{

bool scalarTypeOf(int vtkDataType, ScalarType& type)
{
  switch (vtkDataType)
  {
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      type = ScalarType::Int8;
      return true;
    case VTK_UNSIGNED_CHAR:
      type = ScalarType::UInt8;
      return true;
    case VTK_SHORT:
      type = ScalarType::Int16;
      return true;
    case VTK_UNSIGNED_SHORT:
      type = ScalarType::UInt16;
      return true;
    case VTK_INT:
      type = ScalarType::Int32;
      return true;
    case VTK_UNSIGNED_INT:
      type = ScalarType::UInt32;
      return true;
    case VTK_FLOAT:
      type = ScalarType::Float32;
      return true;
    case VTK_DOUBLE:
      type = ScalarType::Float64;
      return true;
  }
  return false;
}

ScalarView viewScalars(vtkImageData* image, vtkDataArray* array, int component, std::string& error)
{
  ScalarView result;
  error.clear();
  if (!array)
  {
    error = "no point scalars to use: the input has no active point scalars or no point array of the requested name";
    return result;
  }
  const std::string name = array->GetName() ? array->GetName() : "";
  if (image->GetPointData()->GetAbstractArray(name.c_str()) != array && image->GetPointData()->GetScalars() != array)
  {
    error = "array '" + name + "' is not point data: the iso-surface needs point scalars";
    return result;
  }
  ScalarType type;
  if (!scalarTypeOf(array->GetDataType(), type))
  {
    error = "array '" + name + "' has type " + array->GetDataTypeAsString() +
      "; supported: (un)signed char, (unsigned) short, (unsigned) int, float, double";
    return result;
  }
  if (component < 0 || component >= array->GetNumberOfComponents())
  {
    error = "array '" + name + "' has " + std::to_string(array->GetNumberOfComponents()) + " component(s); component " +
      std::to_string(component) + " does not exist";
    return result;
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
  v.type = type;
  v.dimensions = { dims[0], dims[1], dims[2] };
  for (int a = 0; a < 3; ++a)
  {
    v.spacing[a] = spacing[a];
    v.origin[a] = origin[a] + extent[2 * a] * spacing[a];
  }
  if (array->GetNumberOfTuples() != image->GetNumberOfPoints())
  {
    error = "array '" + name + "' has " + std::to_string(array->GetNumberOfTuples()) + " values for " +
      std::to_string(image->GetNumberOfPoints()) + " points";
    return ScalarView{};
  }
  try
  {
    v.validate();
  }
  catch (const InvalidInput& e)
  {
    error = e.what();
    return ScalarView{};
  }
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
