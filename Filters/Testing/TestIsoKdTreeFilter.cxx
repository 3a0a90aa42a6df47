// vtkIsoKdTreeFilter: the attached tree equals Core's, travels through copies, files and
// pass-through filters, is rebuilt only when something changed, and bad input fails cleanly.
#include "vtkIsoKdTreeFieldData.h"
#include "vtkIsoKdTreeFilter.h"
#include "vtkIsoScalarView.h"

#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageChangeInformation.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>
#include <vtkTypeUInt16Array.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <unistd.h>

namespace
{
/// Records errors and progress a VTK object reports.
class Recorder : public vtkCommand
{
public:
  static Recorder* New() { return new Recorder; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    if (event == vtkCommand::ErrorEvent)
    {
      errors += std::string(static_cast<const char*>(data)) + "\n";
    }
    else if (event == vtkCommand::ProgressEvent)
    {
      ++progressEvents;
    }
  }
  std::string errors;
  int progressEvents = 0;
};

vtkSmartPointer<vtkImageData> readDefault()
{
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(ISOKD_DATA_DIR "/marschner_lobb.vti");
  reader->Update();
  return reader->GetOutput();
}

std::unique_ptr<isokd::KdTree> attached(vtkImageData* image, const char* array = "density", int component = 0)
{
  const isokd::vtk::ScalarView v = isokd::vtk::viewScalars(image, image->GetPointData()->GetArray(array), component);
  return isokd::vtk::findTree(image->GetFieldData(), v.view, v.key);
}

void expectSameNodes(const isokd::KdTree& a, const isokd::KdTree& b)
{
  ASSERT_EQ(a.nodes().size(), b.nodes().size());
  EXPECT_EQ(std::memcmp(a.nodes().data(), b.nodes().data(), a.nodes().size() * sizeof(isokd::KdNode)), 0);
  EXPECT_EQ(a.farOffsets(), b.farOffsets());
  EXPECT_EQ(a.levels().base(), b.levels().base());
  EXPECT_EQ(a.levels().step(), b.levels().step());
}

TEST(IsoKdTreeFilter, AttachesCoresTreeForEverySplitMethod)
{
  vtkSmartPointer<vtkImageData> image = readDefault();
  const isokd::vtk::ScalarView v = isokd::vtk::viewScalars(image, image->GetPointData()->GetScalars(), 0);
  for (int method :
    { vtkIsoKdTreeFilter::MIDPOINT, vtkIsoKdTreeFilter::SURFACE_AREA_HEURISTIC, vtkIsoKdTreeFilter::HYBRID })
  {
    vtkNew<vtkIsoKdTreeFilter> filter;
    filter->SetInputData(image);
    filter->SetSplitMethod(method);
    filter->SetIsoValue(0.5);
    filter->SetLeafSize(8);
    filter->Update();
    isokd::KdTreeOptions options;
    options.policy = isokd::SplitPolicy(method);
    options.isoValue = 0.5;
    options.leafSize = 8;
    const isokd::KdTree expected(v.view, options);
    const auto tree = attached(filter->GetOutput());
    ASSERT_TRUE(tree);
    expectSameNodes(*tree, expected);
    EXPECT_EQ(filter->GetNumberOfNodes(), vtkIdType(expected.nodes().size()));
    EXPECT_EQ(filter->GetMaximumDepth(), expected.statistics().maxDepth);
    EXPECT_EQ(filter->GetSummedAreaTableBytes() > 0, method != vtkIsoKdTreeFilter::MIDPOINT);
    // The output shares the scalars; the input's field data is untouched.
    EXPECT_EQ(filter->GetOutput()->GetPointData()->GetScalars(), image->GetPointData()->GetScalars());
    EXPECT_EQ(image->GetFieldData()->GetAbstractArray(isokd::vtk::NodesArrayName), nullptr);
  }
}

TEST(IsoKdTreeFilter, RebuildsOnlyWhenSomethingChanged)
{
  vtkNew<vtkIsoKdTreeFilter> filter;
  filter->SetInputData(readDefault());
  filter->Update();
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfBuilds(), 1);
  filter->SetLeafSize(8); // the default: no change
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfBuilds(), 1);
  filter->SetLeafSize(6);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfBuilds(), 2);
  filter->GetInput()->Modified();
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfBuilds(), 3);
}

TEST(IsoKdTreeFilter, KeepsTheImageGeometryAndDirection)
{
  // The tree lives in index space: an oriented image keeps its direction matrix (the mapper
  // places the volume by it) and gets the same tree as the axis-aligned image.
  vtkSmartPointer<vtkImageData> image = readDefault();
  vtkNew<vtkImageData> oriented;
  oriented->ShallowCopy(image);
  oriented->SetDirectionMatrix(0, -1, 0, 1, 0, 0, 0, 0, 1);
  vtkNew<vtkIsoKdTreeFilter> filter;
  filter->SetInputData(oriented);
  filter->Update();
  vtkImageData* out = filter->GetOutput();
  for (int n = 0; n < 9; ++n)
  {
    EXPECT_EQ(oriented->GetDirectionMatrix()->GetData()[n], out->GetDirectionMatrix()->GetData()[n]);
  }
  const auto orientedTree = attached(out);
  vtkNew<vtkIsoKdTreeFilter> plain;
  plain->SetInputData(image);
  plain->Update();
  const auto plainTree = attached(plain->GetOutput());
  ASSERT_TRUE(orientedTree && plainTree);
  ASSERT_EQ(plainTree->nodes().size(), orientedTree->nodes().size());
  EXPECT_EQ(0,
    std::memcmp(
      plainTree->nodes().data(), orientedTree->nodes().data(), plainTree->nodes().size() * sizeof(isokd::KdNode)));
}

TEST(IsoKdTreeFilter, TreeSurvivesCopiesFiltersAndFiles)
{
  vtkNew<vtkIsoKdTreeFilter> filter;
  filter->SetInputData(readDefault());
  filter->SetSplitMethodToSurfaceAreaHeuristic();
  filter->SetIsoValue(0.5);
  vtkNew<vtkImageChangeInformation> passThrough; // a downstream filter that passes the data on
  passThrough->SetInputConnection(filter->GetOutputPort());
  passThrough->SetOutputOrigin(-1.0, -1.0, -1.0);
  passThrough->Update();
  const auto original = attached(filter->GetOutput());
  ASSERT_TRUE(original);
  const auto afterFilter = attached(passThrough->GetOutput());
  ASSERT_TRUE(afterFilter);
  expectSameNodes(*afterFilter, *original);

  vtkNew<vtkImageData> copy;
  copy->ShallowCopy(filter->GetOutput());
  expectSameNodes(*attached(copy), *original);

  const std::string path =
    (std::filesystem::temp_directory_path() / ("isokd-filter-" + std::to_string(::getpid()) + ".vti")).string();
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputConnection(filter->GetOutputPort());
  writer->SetFileName(path.c_str());
  writer->SetDataModeToBinary();
  ASSERT_EQ(writer->Write(), 1);
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  const auto fromFile = attached(reader->GetOutput());
  ASSERT_TRUE(fromFile);
  expectSameNodes(*fromFile, *original);
  std::filesystem::remove(path);
}

TEST(IsoKdTreeFilter, StaleOrForeignTreesAreRefused)
{
  vtkNew<vtkIsoKdTreeFilter> filter;
  filter->SetInputData(readDefault());
  filter->Update();
  vtkNew<vtkImageData> changed;
  changed->DeepCopy(filter->GetOutput());
  auto* values = vtkFloatArray::SafeDownCast(changed->GetPointData()->GetScalars());
  values->SetValue(1234, values->GetValue(1234) + 0.25f);
  const isokd::vtk::ScalarView v = isokd::vtk::viewScalars(changed, values, 0);
  try
  {
    isokd::vtk::findTree(changed->GetFieldData(), v.view, v.key);
    FAIL() << "a tree of other scalars must be refused";
  }
  catch (const isokd::InvalidInput& e)
  {
    EXPECT_NE(std::string(e.what()).find("other scalar values"), std::string::npos) << e.what();
  }
  EXPECT_THROW(isokd::vtk::findTree(changed->GetFieldData(), v.view, "other"), isokd::InvalidInput);
  // No tree at all is not an error.
  vtkNew<vtkImageData> plain;
  plain->ShallowCopy(readDefault());
  EXPECT_EQ(attached(plain), nullptr);
}

/// The tree's own arrays edited after the build (as in a saved .vti), or taken from another image
/// of the same dimensions: refused by the checksum instead of used (once a blank image or
/// hundreds of missing pixels).
TEST(IsoKdTreeFilter, EditedOrSwappedTreeArraysAreRefused)
{
  vtkNew<vtkIsoKdTreeFilter> filter;
  filter->SetInputData(readDefault());
  filter->Update();
  auto expectRefused = [](vtkImageData* image, const char* what)
  {
    try
    {
      attached(image);
      ADD_FAILURE() << what << ": accepted";
    }
    catch (const isokd::InvalidInput& e)
    {
      EXPECT_NE(std::string(e.what()).find("kD-tree"), std::string::npos) << what << ": " << e.what();
    }
  };
  auto copy = [&]()
  {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->DeepCopy(filter->GetOutput());
    return image;
  };
  auto nodes = [](vtkImageData* image)
  { return vtkTypeUInt16Array::SafeDownCast(image->GetFieldData()->GetAbstractArray(isokd::vtk::NodesArrayName)); };
  ASSERT_NE(attached(copy()), nullptr);
  vtkSmartPointer<vtkImageData> image = copy();
  nodes(image)->SetTypedComponent(0, 1, 0); // the root's max level
  expectRefused(image, "root max 0");
  image = copy();
  nodes(image)->SetTypedComponent(1, 1, 0); // node 1's max level
  expectRefused(image, "node 1 max 0");
  image = copy();
  nodes(image)->SetTypedComponent(1, 1, std::uint16_t(nodes(image)->GetTypedComponent(1, 1) - 1)); // narrowed
  expectRefused(image, "node 1 narrowed");
  image = copy();
  auto* levels = vtkDoubleArray::SafeDownCast(image->GetFieldData()->GetAbstractArray(isokd::vtk::LevelsArrayName));
  levels->SetValue(1, 2.0 * levels->GetValue(1));
  expectRefused(image, "levels rescaled");
  // The tree arrays of another image with the same dimensions (its Info and Array too).
  vtkSmartPointer<vtkImageData> other = copy();
  auto* values = vtkFloatArray::SafeDownCast(other->GetPointData()->GetScalars());
  for (vtkIdType n = 0; n < values->GetNumberOfValues(); ++n)
  {
    values->SetValue(n, 1.0f - values->GetValue(n));
  }
  vtkNew<vtkIsoKdTreeFilter> otherFilter;
  otherFilter->SetInputData(other);
  otherFilter->Update();
  image = copy();
  for (const char* name : { isokd::vtk::NodesArrayName, isokd::vtk::FarOffsetsArrayName, isokd::vtk::LevelsArrayName })
  {
    image->GetFieldData()->AddArray(otherFilter->GetOutput()->GetFieldData()->GetAbstractArray(name));
  }
  expectRefused(image, "another image's tree arrays");
}

TEST(IsoKdTreeFilter, ChosenArrayAndComponent)
{
  vtkSmartPointer<vtkImageData> image = readDefault();
  vtkNew<vtkFloatArray> pair;
  pair->SetName("pair");
  pair->SetNumberOfComponents(2);
  pair->SetNumberOfTuples(image->GetNumberOfPoints());
  auto* density = vtkFloatArray::SafeDownCast(image->GetPointData()->GetScalars());
  for (vtkIdType n = 0; n < image->GetNumberOfPoints(); ++n)
  {
    pair->SetTuple2(n, 0.0, density->GetValue(n));
  }
  image->GetPointData()->AddArray(pair);
  vtkNew<vtkIsoKdTreeFilter> filter;
  filter->SetInputData(image);
  filter->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "pair");
  filter->SetComponent(1);
  filter->Update();
  vtkNew<vtkIsoKdTreeFilter> onDensity;
  onDensity->SetInputData(readDefault());
  onDensity->Update();
  expectSameNodes(*attached(filter->GetOutput(), "pair", 1), *attached(onDensity->GetOutput()));
}

TEST(IsoKdTreeFilter, ReportsProgress)
{
  vtkNew<vtkIsoKdTreeFilter> filter;
  vtkNew<Recorder> recorder;
  filter->AddObserver(vtkCommand::ProgressEvent, recorder);
  filter->SetInputData(readDefault());
  filter->SetNumberOfThreads(1);
  filter->Update();
  EXPECT_GT(recorder->progressEvents, 1);
}

std::string errorsOf(vtkIsoKdTreeFilter* filter)
{
  vtkNew<Recorder> recorder;
  filter->AddObserver(vtkCommand::ErrorEvent, recorder);
  filter->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, recorder);
  filter->Update();
  return recorder->errors;
}

TEST(IsoKdTreeFilter, BadInputFailsWithAnError)
{
  vtkNew<vtkImageData> noScalars;
  noScalars->SetDimensions(4, 4, 4);
  vtkNew<vtkIsoKdTreeFilter> a;
  a->SetInputData(noScalars);
  EXPECT_NE(errorsOf(a).find("no point scalars"), std::string::npos);

  vtkNew<vtkIsoKdTreeFilter> b;
  b->SetInputData(readDefault());
  b->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "nope");
  EXPECT_NE(errorsOf(b).find("no point scalars"), std::string::npos);

  vtkNew<vtkImageData> flat;
  flat->SetDimensions(8, 8, 1);
  flat->AllocateScalars(VTK_FLOAT, 1);
  vtkNew<vtkIsoKdTreeFilter> c;
  c->SetInputData(flat);
  EXPECT_NE(errorsOf(c).find("at least 2"), std::string::npos);

  vtkNew<vtkSphereSource> sphere; // not image data: the pipeline refuses it
  vtkNew<vtkIsoKdTreeFilter> d;
  d->SetInputConnection(sphere->GetOutputPort());
  EXPECT_NE(errorsOf(d).find("vtkImageData"), std::string::npos);

  vtkNew<vtkImageData> longs;
  longs->SetDimensions(3, 3, 3);
  longs->AllocateScalars(VTK_LONG_LONG, 1);
  vtkNew<vtkIsoKdTreeFilter> e;
  e->SetInputData(longs);
  EXPECT_NE(errorsOf(e).find("supported"), std::string::npos);
}
} // namespace
