#include "vtkIsoPicker.h"

#include "vtkIsoRayCastMapper.h"

#include "isokd/Picking.h"

#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkVolume.h"

vtkStandardNewMacro(vtkIsoPicker);

//------------------------------------------------------------------------------
vtkIsoPicker::vtkIsoPicker() = default;

//------------------------------------------------------------------------------
vtkIsoPicker::~vtkIsoPicker() = default;

//------------------------------------------------------------------------------
void vtkIsoPicker::Initialize()
{
  this->Superclass::Initialize();
  this->ClearIsoSurfacePick();
}

//------------------------------------------------------------------------------
void vtkIsoPicker::ClearIsoSurfacePick()
{
  this->PickNormal[0] = this->PickNormal[1] = this->PickNormal[2] = 0.0;
  this->IsoSurfaceIndex = -1;
  this->CellIJK[0] = this->CellIJK[1] = this->CellIJK[2] = -1;
}

//------------------------------------------------------------------------------
vtkVolume* vtkIsoPicker::GetVolume()
{
  return vtkVolume::SafeDownCast(this->GetProp3D());
}

//------------------------------------------------------------------------------
double vtkIsoPicker::IntersectWithLine(const double p1[3], const double p2[3], double tol, vtkAssemblyPath* path,
  vtkProp3D* prop, vtkAbstractMapper3D* mapper)
{
  auto* isoMapper = vtkIsoRayCastMapper::SafeDownCast(mapper);
  auto* volume = vtkVolume::SafeDownCast(prop);
  if (!isoMapper || !volume)
  {
    // Picked as vtkPicker picks it; when it becomes the nearest, the iso-surface fields go.
    const double nearest = this->GlobalTMin;
    const double t = this->Superclass::IntersectWithLine(p1, p2, tol, path, prop, mapper);
    if (this->GlobalTMin != nearest)
    {
      this->ClearIsoSurfacePick();
    }
    return t;
  }
  isokd::PickedPoint picked;
  if (!isoMapper->PickFirstHit(this->Renderer, volume, this->SelectionPoint[0], this->SelectionPoint[1], picked))
  {
    return VTK_DOUBLE_MAX;
  }
  // The pick line p1 -> p2 (near to far clipping plane) is in the volume's own coordinates:
  // the point's parameter along it orders this pick among the other props'.
  vtkNew<vtkMatrix4x4> toVolume;
  vtkMatrix4x4::Invert(volume->GetMatrix(), toVolume);
  double world[4] = { picked.position.x, picked.position.y, picked.position.z, 1.0 }, local[4];
  toVolume->MultiplyPoint(world, local);
  double along = 0.0, length = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    along += (local[a] / local[3] - p1[a]) * (p2[a] - p1[a]);
    length += (p2[a] - p1[a]) * (p2[a] - p1[a]);
  }
  const double t = length > 0.0 ? along / length : VTK_DOUBLE_MAX;
  if (!(t >= 0.0 && t <= 1.0))
  {
    return VTK_DOUBLE_MAX; // outside the camera's clipping range
  }
  if (t < this->GlobalTMin)
  {
    double mapperPosition[3] = { local[0] / local[3], local[1] / local[3], local[2] / local[3] };
    this->MarkPicked(path, prop, mapper, t, mapperPosition);
    // The exact world point, not its round trip through the volume's matrix.
    this->PickPosition[0] = picked.position.x;
    this->PickPosition[1] = picked.position.y;
    this->PickPosition[2] = picked.position.z;
    this->PickNormal[0] = picked.normal.x;
    this->PickNormal[1] = picked.normal.y;
    this->PickNormal[2] = picked.normal.z;
    this->IsoSurfaceIndex = picked.surface;
    this->CellIJK[0] = picked.cell[0];
    this->CellIJK[1] = picked.cell[1];
    this->CellIJK[2] = picked.cell[2];
  }
  return t;
}

//------------------------------------------------------------------------------
void vtkIsoPicker::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "PickNormal: (" << this->PickNormal[0] << ", " << this->PickNormal[1] << ", " << this->PickNormal[2]
     << ")\n";
  os << indent << "IsoSurfaceIndex: " << this->IsoSurfaceIndex << "\n";
  os << indent << "CellIJK: (" << this->CellIJK[0] << ", " << this->CellIJK[1] << ", " << this->CellIJK[2] << ")\n";
}
