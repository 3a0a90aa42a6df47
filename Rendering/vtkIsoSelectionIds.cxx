#include "vtkIsoSelectionIds.h"

#include "vtkHardwareSelector.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdint>

namespace isokd::vtk
{
namespace
{
/// A grid point's or a cell's id in a vtkImageData of `side` points or cells per axis.
vtkIdType flatId(const CellIndex& ijk, const std::array<vtkIdType, 3>& side)
{
  return ijk[0] + side[0] * (ijk[1] + side[1] * vtkIdType(ijk[2]));
}
} // namespace

glm::dmat4 throughPixelCorners(const glm::dmat4& clipToWorld, int width, int height)
{
  // Half a pixel is 1/width of the normalized device range [-1, 1]; the translation acts on
  // homogeneous clip coordinates (x - w/width, ...), so it moves the rays for any projection.
  return clipToWorld * glm::translate(glm::dmat4(1.0), glm::dvec3(-1.0 / width, -1.0 / height, 0.0));
}

void writeSelectionIds(vtkHardwareSelector* selector, const std::array<int, 3>& dimensions,
  const RenderedImage& corners, RenderedImage& centres)
{
  const std::array<vtkIdType, 3> points{ dimensions[0], dimensions[1], dimensions[2] };
  const std::array<vtkIdType, 3> cells{ points[0] - 1, points[1] - 1, points[2] - 1 };
  selector->UpdateMaximumPointId(points[0] * points[1] * points[2] - 1);
  selector->UpdateMaximumCellId(cells[0] * cells[1] * cells[2] - 1);
  const int pass = selector->GetCurrentPass();
  const bool pointIds = pass == vtkHardwareSelector::POINT_ID_LOW24 || pass == vtkHardwareSelector::POINT_ID_HIGH24;
  const bool cellIds = pass == vtkHardwareSelector::CELL_ID_LOW24 || pass == vtkHardwareSelector::CELL_ID_HIGH24;
  const bool high = pass == vtkHardwareSelector::POINT_ID_HIGH24 || pass == vtkHardwareSelector::CELL_ID_HIGH24;
  // The prop's value for the other passes (the selector sets it per pass: prop id, process id,
  // composite index), as the bytes vtkHardwareSelector::Convert made it from.
  std::uint32_t propValue = 0;
  const float* color = selector->GetPropColorValue();
  for (int c = 0; c < 3; ++c)
  {
    propValue |= std::uint32_t(std::lround(color[c] * 255.0f)) << (8 * c);
  }
  const std::size_t pixels = std::size_t(centres.width) * centres.height;
  for (std::size_t n = 0; n < pixels; ++n)
  {
    std::uint8_t* p = &centres.rgba[4 * n];
    if (centres.surface[n] < 0 || corners.surface[n] < 0)
    {
      p[0] = p[1] = p[2] = p[3] = 0;
      continue;
    }
    std::uint64_t value = propValue;
    if (pointIds || cellIds)
    {
      const vtkIdType id = pointIds ? flatId(corners.nearestPoint[n], points) : flatId(corners.hitCell[n], cells);
      value = high ? std::uint64_t(id) >> 24 : std::uint64_t(id);
    }
    p[0] = std::uint8_t(value & 0xff);
    p[1] = std::uint8_t(value >> 8 & 0xff);
    p[2] = std::uint8_t(value >> 16 & 0xff);
    p[3] = 255;
  }
}
} // namespace isokd::vtk
