#include "vtkIsoKdTreeFilter.h"

#include "vtkIsoKdTreeFieldData.h"
#include "vtkIsoScalarView.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <thread>

// The filter's constants are Core's enums (EnumNames.h tables; IsoKD.xml is checked against them).
static_assert(vtkIsoKdTreeFilter::MIDPOINT == int(isokd::SplitPolicy::Midpoint) &&
    vtkIsoKdTreeFilter::SURFACE_AREA_HEURISTIC == int(isokd::SplitPolicy::SurfaceAreaHeuristic) &&
    vtkIsoKdTreeFilter::HYBRID == int(isokd::SplitPolicy::Hybrid),
  "split constants");
static_assert(int(isokd::SahCost::A) == 0 && int(isokd::SahCost::C) == 2, "SahCostFormula is 0 (a) to 2 (c)");

vtkStandardNewMacro(vtkIsoKdTreeFilter);

//------------------------------------------------------------------------------
vtkIsoKdTreeFilter::vtkIsoKdTreeFilter()
  : LeafSize(isokd::KdTreeOptions{}.leafSize)
{
  this->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

//------------------------------------------------------------------------------
vtkIsoKdTreeFilter::~vtkIsoKdTreeFilter() = default;

//------------------------------------------------------------------------------
int vtkIsoKdTreeFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  if (!input || !output)
  {
    vtkErrorMacro("vtkIsoKdTreeFilter needs a vtkImageData input");
    return 0;
  }
  output->ShallowCopy(input);
  // The tree goes into the output's own field data, never into the input's.
  vtkNew<vtkFieldData> fieldData;
  fieldData->ShallowCopy(input->GetFieldData());
  output->SetFieldData(fieldData);

  vtkDataArray* array = this->GetInputArrayToProcess(0, inputVector);
  vtkInformation* selection = this->GetInputArrayInformation(0);
  const char* selectedName =
    selection->Has(vtkDataObject::FIELD_NAME()) ? selection->Get(vtkDataObject::FIELD_NAME()) : nullptr;
  if (!array && (!selectedName || !selectedName[0]) && !selection->Has(vtkDataObject::FIELD_ATTRIBUTE_TYPE()))
  {
    // Nothing chosen (e.g. ParaView before the input's arrays were known).
    array = isokd::vtk::defaultPointScalars(input);
  }
  isokd::KdTreeOptions options;
  options.policy = isokd::SplitPolicy(this->SplitMethod);
  options.leafSize = this->LeafSize;
  options.isoValue = this->IsoValue;
  options.sahCost = isokd::SahCost(this->SahCostFormula);
  options.hybridRatio = this->HybridRatio;
  options.threads = this->NumberOfThreads;
  // Progress events only from the thread that runs the pipeline (observers may not be thread-safe).
  const std::thread::id caller = std::this_thread::get_id();
  options.progress = [this, caller](double fraction)
  {
    if (std::this_thread::get_id() == caller)
    {
      this->UpdateProgress(fraction);
    }
  };
  try
  {
    const isokd::vtk::ScalarView scalars = isokd::vtk::viewScalars(input, array, this->Component);
    const isokd::KdTree tree(scalars.view, options);
    isokd::vtk::attachTree(fieldData, tree, scalars.view, scalars.key);
    const isokd::BuildStatistics& s = tree.statistics();
    this->NumberOfNodes = s.nodes;
    this->MaximumDepth = s.maxDepth;
    this->TreeBytes = s.bytes;
    this->SummedAreaTableBytes = s.satBytes;
    this->BuildSeconds = s.seconds;
    ++this->NumberOfBuilds;
  }
  catch (const isokd::InvalidInput& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkIsoKdTreeFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SplitMethod: " << isokd::labelOf(isokd::SplitPolicy(this->SplitMethod)) << "\n";
  os << indent << "LeafSize: " << this->LeafSize << "\n";
  os << indent << "IsoValue: " << this->IsoValue << "\n";
  os << indent << "SahCostFormula: " << isokd::labelOf(isokd::SahCost(this->SahCostFormula)) << "\n";
  os << indent << "HybridRatio: " << this->HybridRatio << "\n";
  os << indent << "Component: " << this->Component << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "NumberOfNodes: " << this->NumberOfNodes << "\n";
  os << indent << "MaximumDepth: " << this->MaximumDepth << "\n";
  os << indent << "TreeBytes: " << this->TreeBytes << "\n";
  os << indent << "SummedAreaTableBytes: " << this->SummedAreaTableBytes << "\n";
  os << indent << "BuildSeconds: " << this->BuildSeconds << "\n";
  os << indent << "NumberOfBuilds: " << this->NumberOfBuilds << "\n";
}
