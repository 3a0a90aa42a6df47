/**
 * @class   vtkSMIsoKDRepresentationProxy
 * @brief   the client-side proxy of the "IsoKD Ray Cast" representation
 *
 * ParaView picks a colour array for a few representation types only ("Volume", "Slice",
 * "NVIDIA IndeX", in vtkSMPVRepresentationProxy::SetRepresentationType); switched to any other,
 * an image stays "Solid Color" and a volume representation draws nothing. This proxy watches
 * its parent representation: when "Representation" becomes "IsoKD Ray Cast" it does what
 * ParaView does for "Volume" (colour by the first point array, colour map rescaled to its
 * range) and what an iso-surface renderer needs to show a surface at once: shading on, and an
 * iso-value at the mid-range of the traced (colour) array when none of the iso-values lies in
 * its range, also whenever the colour array changes (ParaView proposes an iso-value from the
 * active scalars, which need not be the colour array). Choices the user made are kept (a
 * colour array, iso-values of which one can be drawn, Shade changed from its default). Works
 * wherever proxies live: the GUI, pvpython, pvbatch, client-server.
 */
#ifndef vtkSMIsoKDRepresentationProxy_h
#define vtkSMIsoKDRepresentationProxy_h

#include "IsoKDParaViewModule.h"
#include "vtkSMRepresentationProxy.h"

class ISOKDPARAVIEW_EXPORT vtkSMIsoKDRepresentationProxy : public vtkSMRepresentationProxy
{
public:
  static vtkSMIsoKDRepresentationProxy* New();
  vtkTypeMacro(vtkSMIsoKDRepresentationProxy, vtkSMRepresentationProxy);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The representation type this proxy stands for in its parent.
  static constexpr const char* TypeName = "IsoKD Ray Cast";

protected:
  vtkSMIsoKDRepresentationProxy();
  ~vtkSMIsoKDRepresentationProxy() override;

  void CreateVTKObjects() override;

private:
  vtkSMIsoKDRepresentationProxy(const vtkSMIsoKDRepresentationProxy&) = delete;
  void operator=(const vtkSMIsoKDRepresentationProxy&) = delete;

  void OnParentPropertyModified(vtkObject*, unsigned long, void* propertyName);
  /// Colouring, shading and iso-value defaults on the parent, as described above.
  void SetUpParent();
  /// When no iso-value lies in the colour array's range: one at its mid-range. True if set.
  bool KeepIsoValuesInTracedRange();

  unsigned long ParentObserver = 0;
  bool SettingUp = false;
};

#endif
