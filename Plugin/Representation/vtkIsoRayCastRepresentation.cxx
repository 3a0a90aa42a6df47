#include "vtkIsoRayCastRepresentation.h"

#include "vtkImageData.h"
#include "vtkInformationVector.h"
#include "vtkIsoRayCastMapper.h"
#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkIsoRayCastRepresentation);

//------------------------------------------------------------------------------
vtkIsoRayCastRepresentation::vtkIsoRayCastRepresentation()
{
  auto mapper = vtkSmartPointer<vtkIsoRayCastMapper>::New();
  this->IntersectionMethod = mapper->GetIntersectionMethod();
  this->Acceleration = mapper->GetAcceleration();
  this->LeafSize = mapper->GetLeafSize();
  this->GridCellSize = mapper->GetGridCellSize();
  this->NumberOfThreads = mapper->GetNumberOfThreads();
  this->ImageSampleDistance = mapper->GetImageSampleDistance();
  this->Shadows = mapper->GetShadows();
  this->AmbientOcclusionSamples = mapper->GetAmbientOcclusionSamples();
  this->AmbientOcclusionRadius = mapper->GetAmbientOcclusionRadius();
  this->VolumeMapper = mapper;
}

//------------------------------------------------------------------------------
vtkIsoRayCastRepresentation::~vtkIsoRayCastRepresentation() = default;

//------------------------------------------------------------------------------
int vtkIsoRayCastRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (inputVector[0]->GetNumberOfInformationObjects() == 1)
  {
    vtkImageData* image = vtkImageData::GetData(inputVector[0], 0);
    if (image && image->GetNumberOfPoints() == 0)
    {
      vtkWarningMacro("IsoKD Ray Cast: this process's piece of the volume is empty; nothing is drawn for it");
    }
  }
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

//------------------------------------------------------------------------------
void vtkIsoRayCastRepresentation::UpdateMapperParameters()
{
  this->Superclass::UpdateMapperParameters();
  auto* mapper = vtkIsoRayCastMapper::SafeDownCast(this->VolumeMapper);
  mapper->SetBlendModeToIsoSurface();
  mapper->SetIntersectionMethod(this->IntersectionMethod);
  mapper->SetAcceleration(this->Acceleration);
  mapper->SetLeafSize(this->LeafSize);
  mapper->SetGridCellSize(this->GridCellSize);
  mapper->SetNumberOfThreads(this->NumberOfThreads);
  mapper->SetImageSampleDistance(this->ImageSampleDistance);
  mapper->SetShadows(this->Shadows);
  mapper->SetAmbientOcclusionSamples(this->AmbientOcclusionSamples);
  mapper->SetAmbientOcclusionRadius(this->AmbientOcclusionRadius);
}

//------------------------------------------------------------------------------
void vtkIsoRayCastRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IntersectionMethod: " << this->IntersectionMethod << "\n";
  os << indent << "Acceleration: " << this->Acceleration << "\n";
  os << indent << "LeafSize: " << this->LeafSize << "\n";
  os << indent << "GridCellSize: " << this->GridCellSize << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "Shadows: " << this->Shadows << "\n";
  os << indent << "AmbientOcclusionSamples: " << this->AmbientOcclusionSamples << "\n";
  os << indent << "AmbientOcclusionRadius: " << this->AmbientOcclusionRadius << "\n";
  if (auto* mapper = vtkIsoRayCastMapper::SafeDownCast(this->VolumeMapper))
  {
    os << indent << "LastTraceSeconds: " << mapper->GetLastRenderSeconds() << "\n"; // this process's
    os << indent << "LastOcclusionRays: " << mapper->GetLastOcclusionRays() << "\n";
    os << indent << "LastKernel: " << mapper->GetLastKernel() << "\n";
  }
}
