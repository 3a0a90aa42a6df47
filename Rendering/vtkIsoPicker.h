/**
 * @class   vtkIsoPicker
 * @brief   picks the exact iso-surface point that vtkIsoRayCastMapper draws under the mouse
 *
 * A vtkPicker for interactors and widgets (`interactor->SetPicker(picker)`): a vtkVolume whose
 * mapper is a vtkIsoRayCastMapper is picked where the ray through the display point first
 * crosses one of its iso-surfaces, exactly as the mapper's next frame traces that pixel (same
 * camera, placement, clipping planes, cropping and tie rule; its cached kD-tree, no rebuild),
 * not at its bounds. Other props are picked as vtkPicker picks them, and the nearest pick
 * wins. After a pick: GetPickPosition() (world), GetPickNormal() (unit, towards the viewer),
 * GetIsoSurfaceIndex(), GetCellIJK(), GetVolume() / GetProp3D() and GetMapper(); the start,
 * pick and end pick events fire as for vtkPicker. A miss returns 0 and clears them.
 */
#ifndef vtkIsoPicker_h
#define vtkIsoPicker_h

#include "IsoKDRenderingModule.h"
#include "vtkPicker.h"

class vtkVolume;

class ISOKDRENDERING_EXPORT vtkIsoPicker : public vtkPicker
{
public:
  static vtkIsoPicker* New();
  vtkTypeMacro(vtkIsoPicker, vtkPicker);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The picked iso-surface point (valid when the last pick hit a vtkIsoRayCastMapper's volume):
   * the unit surface normal turned towards the viewer, the index of the iso-value in the
   * volume property's list, the cell (i, j, k) holding the point, the volume.
   */
  vtkGetVector3Macro(PickNormal, double);
  vtkGetMacro(IsoSurfaceIndex, int);
  vtkGetVector3Macro(CellIJK, int);
  vtkVolume* GetVolume();
  ///@}

protected:
  vtkIsoPicker();
  ~vtkIsoPicker() override;

  void Initialize() override;
  double IntersectWithLine(const double p1[3], const double p2[3], double tol, vtkAssemblyPath* path, vtkProp3D* prop,
    vtkAbstractMapper3D* mapper) override;

  double PickNormal[3] = { 0.0, 0.0, 0.0 };
  int IsoSurfaceIndex = -1;
  int CellIJK[3] = { -1, -1, -1 };

private:
  void ClearIsoSurfacePick();

  vtkIsoPicker(const vtkIsoPicker&) = delete;
  void operator=(const vtkIsoPicker&) = delete;
};

#endif
