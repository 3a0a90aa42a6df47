#include "vtkSMIsoKDRepresentationProxy.h"

#include "vtkCommand.h"
#include "vtkDataObject.h"
#include "vtkObjectFactory.h"
#include "vtkPVArrayInformation.h"
#include "vtkSMArrayListDomain.h"
#include "vtkSMPVRepresentationProxy.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyHelper.h"

#include <cstring>

vtkStandardNewMacro(vtkSMIsoKDRepresentationProxy);

//------------------------------------------------------------------------------
vtkSMIsoKDRepresentationProxy::vtkSMIsoKDRepresentationProxy() = default;

//------------------------------------------------------------------------------
vtkSMIsoKDRepresentationProxy::~vtkSMIsoKDRepresentationProxy()
{
  if (vtkSMProxy* parent = this->GetParentProxy())
  {
    parent->RemoveObserver(this->ParentObserver);
  }
}

//------------------------------------------------------------------------------
void vtkSMIsoKDRepresentationProxy::CreateVTKObjects()
{
  if (this->ObjectsCreated)
  {
    return;
  }
  this->Superclass::CreateVTKObjects();
  if (vtkSMProxy* parent = this->GetParentProxy())
  {
    this->ParentObserver = parent->AddObserver(
      vtkCommand::PropertyModifiedEvent, this, &vtkSMIsoKDRepresentationProxy::OnParentPropertyModified);
  }
}

//------------------------------------------------------------------------------
void vtkSMIsoKDRepresentationProxy::OnParentPropertyModified(vtkObject*, unsigned long, void* propertyName)
{
  const char* name = static_cast<const char*>(propertyName);
  if (this->SettingUp || !name || std::strcmp(name, "Representation") != 0)
  {
    return;
  }
  vtkSMProxy* parent = this->GetParentProxy();
  const char* type = vtkSMPropertyHelper(parent, "Representation").GetAsString();
  if (type && std::strcmp(type, TypeName) == 0)
  {
    this->SettingUp = true;
    this->SetUpParent();
    this->SettingUp = false;
  }
}

//------------------------------------------------------------------------------
void vtkSMIsoKDRepresentationProxy::SetUpParent()
{
  auto* parent = vtkSMPVRepresentationProxy::SafeDownCast(this->GetParentProxy());
  if (!parent)
  {
    return;
  }
  if (!parent->GetUsingScalarColoring())
  {
    // As vtkSMPVRepresentationProxy::SetRepresentationType does for "Volume": the first point
    // array of the colour array domain.
    vtkSMProperty* colorArray = parent->GetProperty("ColorArrayName");
    auto* arrays = colorArray ? colorArray->FindDomain<vtkSMArrayListDomain>() : nullptr;
    for (unsigned int n = 0; arrays && n < arrays->GetNumberOfStrings(); ++n)
    {
      if (arrays->GetFieldAssociation(n) == vtkDataObject::POINT)
      {
        if (parent->SetScalarColoring(arrays->GetString(n), vtkDataObject::POINT))
        {
          parent->RescaleTransferFunctionToDataRange(true);
        }
        break;
      }
    }
  }
  vtkSMProperty* shade = parent->GetProperty("Shade");
  if (shade && shade->IsValueDefault())
  {
    vtkSMPropertyHelper(shade).Set(1);
  }
  vtkSMProperty* isoValues = parent->GetProperty("IsosurfaceValues");
  vtkPVArrayInformation* info = parent->GetArrayInformationForColorArray();
  if (isoValues && vtkSMPropertyHelper(isoValues).GetNumberOfElements() == 0 && info)
  {
    double range[2];
    info->GetComponentFiniteRange(0, range);
    if (range[0] <= range[1])
    {
      vtkSMPropertyHelper(isoValues).Set(0.5 * (range[0] + range[1]));
    }
  }
  parent->UpdateVTKObjects();
}

//------------------------------------------------------------------------------
void vtkSMIsoKDRepresentationProxy::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
