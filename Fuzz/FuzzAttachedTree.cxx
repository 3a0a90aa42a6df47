// Fuzz target: the kD-tree attached to a vtkImageData as field data, as a forged or corrupt .vti
// file or a foreign pipeline delivers it. A genuine tree is attached, then the fuzzer's bytes
// replace arrays by others of arbitrary class, component count and length, and overwrite
// values. isokd::vtk::findTree must refuse with InvalidInput or return a tree that rays then
// traverse safely (no crash, no out-of-bounds read under ASan, no hang).
#include "FuzzInput.h"

#include "vtkIsoKdTreeFieldData.h"

#include "kernels/FirstHit.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkStringArray.h>
#include <vtkTypeUInt16Array.h>
#include <vtkTypeUInt32Array.h>
#include <vtkTypeUInt64Array.h>
#include <vtkUnsignedLongArray.h>
#include <vtkUnsignedShortArray.h>

#include <glm/geometric.hpp>

#include <cstring>
#include <vector>

namespace
{
vtkSmartPointer<vtkAbstractArray> arbitraryArray(isokd::fuzz::FuzzInput& in, const char* name)
{
  vtkSmartPointer<vtkAbstractArray> array;
  switch (in.take<std::uint8_t>() % 8)
  {
    case 0:
      array = vtkSmartPointer<vtkTypeUInt16Array>::New();
      break;
    case 1:
      array = vtkSmartPointer<vtkTypeUInt32Array>::New();
      break;
    case 2:
      array = vtkSmartPointer<vtkTypeUInt64Array>::New();
      break;
    case 3:
      array = vtkSmartPointer<vtkUnsignedLongArray>::New();
      break;
    case 4:
      array = vtkSmartPointer<vtkUnsignedShortArray>::New();
      break;
    case 5:
      array = vtkSmartPointer<vtkDoubleArray>::New();
      break;
    case 6:
      array = vtkSmartPointer<vtkFloatArray>::New();
      break;
    default:
      array = vtkSmartPointer<vtkStringArray>::New();
      break;
  }
  array->SetName(name);
  array->SetNumberOfComponents(1 + in.take<std::uint8_t>() % 5);
  array->SetNumberOfTuples(in.take<std::uint8_t>() % 64);
  if (auto* data = vtkDataArray::SafeDownCast(array))
  {
    const std::size_t bytes = std::size_t(data->GetNumberOfValues()) * std::size_t(data->GetDataTypeSize());
    auto* raw = static_cast<std::uint8_t*>(data->GetVoidPointer(0));
    for (std::size_t b = 0; b < bytes; ++b)
    {
      raw[b] = in.take<std::uint8_t>();
    }
  }
  else if (auto* strings = vtkStringArray::SafeDownCast(array))
  {
    for (vtkIdType n = 0; n < strings->GetNumberOfValues(); ++n)
    {
      strings->SetValue(n, std::string(1 + in.take<std::uint8_t>() % 8, char('a' + in.take<std::uint8_t>() % 26)));
    }
  }
  return array;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  isokd::fuzz::FuzzInput in(data, size);
  const int dims[3] = { 2 + in.take<std::uint8_t>() % 12, 2 + in.take<std::uint8_t>() % 12,
    2 + in.take<std::uint8_t>() % 12 };
  std::vector<std::uint8_t> scalars(std::size_t(dims[0]) * dims[1] * dims[2]);
  for (std::size_t n = 0; n < scalars.size(); ++n)
  {
    scalars[n] = std::uint8_t(n * 37 + (n >> 3));
  }
  isokd::VolumeView volume;
  volume.scalars = scalars.data();
  volume.type = isokd::ScalarType::UInt8;
  volume.dimensions = { dims[0], dims[1], dims[2] };
  const std::string key = "density";
  vtkNew<vtkFieldData> fieldData;
  isokd::KdTreeOptions options;
  options.leafSize = 1 + in.take<std::uint8_t>() % 4;
  isokd::vtk::attachTree(fieldData, isokd::KdTree(volume, options), volume, key);
  // Step 1: replace some arrays by arbitrary ones, then overwrite some bytes of the others.
  const char* names[] = { isokd::vtk::NodesArrayName, isokd::vtk::FarOffsetsArrayName, isokd::vtk::LevelsArrayName,
    isokd::vtk::InfoArrayName, isokd::vtk::SourceArrayName };
  const std::uint8_t replace = in.take<std::uint8_t>();
  for (int n = 0; n < 5; ++n)
  {
    if (replace & (1u << n))
    {
      fieldData->RemoveArray(names[n]);
      if (replace & (32u << (n % 3)))
      {
        fieldData->AddArray(arbitraryArray(in, names[n]));
      }
    }
  }
  while (in.left() >= 3)
  {
    auto* target = vtkDataArray::SafeDownCast(fieldData->GetAbstractArray(names[in.take<std::uint8_t>() % 5]));
    const std::uint16_t offset = in.take<std::uint16_t>();
    if (target && target->GetNumberOfValues() > 0)
    {
      const std::size_t bytes = std::size_t(target->GetNumberOfValues()) * std::size_t(target->GetDataTypeSize());
      static_cast<std::uint8_t*>(target->GetVoidPointer(0))[offset % bytes] = in.take<std::uint8_t>();
    }
  }
  // Step 2: the mapper's and the filter's reading of it.
  std::unique_ptr<isokd::KdTree> tree;
  try
  {
    tree = isokd::vtk::findTree(fieldData, volume, key);
  }
  catch (const isokd::InvalidInput&)
  {
    return 0; // refused with a message: fine
  }
  if (!tree)
  {
    return 0;
  }
  const isokd::TypedVolume<std::uint8_t> typed(volume);
  const double iso = 100.0;
  const isokd::HitQuery query(
    { isokd::Acceleration::KdTree, nullptr, tree.get() }, isokd::IntersectionMethod::Exact, { iso });
  for (int n = 0; n < 16; ++n)
  {
    isokd::Ray ray;
    ray.origin = glm::dvec3(-1.0, 0.3 + 0.7 * n, 0.5 + 0.4 * n);
    ray.direction = glm::normalize(glm::dvec3(1.0, 0.05 * (n % 5) - 0.1, 0.03 * (n % 3)));
    isokd::TraversalCounters counters;
    isokd::findFirstHit(typed, volume.cells(), isokd::IndexRay(ray, volume), query, counters);
  }
  return 0;
}
