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
  const bool representation = name && std::strcmp(name, "Representation") == 0;
  const bool colorArray = name && std::strcmp(name, "ColorArrayName") == 0;
  if (this->SettingUp || !(representation || colorArray))
  {
    return;
  }
  vtkSMProxy* parent = this->GetParentProxy();
  const char* type = vtkSMPropertyHelper(parent, "Representation").GetAsString();
  if (type && std::strcmp(type, TypeName) == 0)
  {
    this->SettingUp = true;
    if (representation)
    {
      this->SetUpParent();
    }
    else
    {
      this->KeepIsoValuesInTracedRange();
    }
    this->SettingUp = false;
  }
}

//------------------------------------------------------------------------------
bool vtkSMIsoKDRepresentationProxy::KeepIsoValuesInTracedRange()
{
  auto* parent = vtkSMPVRepresentationProxy::SafeDownCast(this->GetParentProxy());
  vtkSMProperty* isoValues = parent ? parent->GetProperty("IsosurfaceValues") : nullptr;
  vtkPVArrayInformation* info = parent ? parent->GetArrayInformationForColorArray() : nullptr;
  if (!isoValues || !info)
  {
    return false;
  }
  // The mapper traces the colour array (its component 0 for vectors, as it warns).
  double range[2];
  info->GetComponentFiniteRange(0, range);
  if (!(range[0] <= range[1]))
  {
    return false;
  }
  vtkSMPropertyHelper values(isoValues);
  for (unsigned int n = 0; n < values.GetNumberOfElements(); ++n)
  {
    const double value = values.GetAsDouble(n);
    if (range[0] <= value && value <= range[1])
    {
      return false; // the user's values are kept while one of them can be drawn
    }
  }
  values.Set(0.5 * (range[0] + range[1]));
  parent->UpdateVTKObjects();
  return true;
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
  this->KeepIsoValuesInTracedRange();
  parent->UpdateVTKObjects();
}

//------------------------------------------------------------------------------
void vtkSMIsoKDRepresentationProxy::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
