// vtkIsoPicker on the project's sphere distance field (radius 0.6, iso 0): picks land on the
// analytic surface and on the z-buffer's point of the same pixel, the nearest of two volumes
// and of other props wins, clipping planes and volume matrices move the pick as they move
// the picture, a miss clears the last pick, events fire with the exact point, the mapper's tree
// is not rebuilt, and bad input returns 0. VTK's hardware selection (what ParaView's selection
// and surface snapping read) reports the cell of the picker's point through the pixel's corner
// and the grid point nearest it.
#include "MapperTestScene.h"
#include "vtkIsoPicker.h"

#include <vtkAssemblyPath.h>
#include <vtkCallbackCommand.h>
#include <vtkHardwareSelector.h>
#include <vtkInformation.h>
#include <vtkPlaneCollection.h>
#include <vtkSelection.h>
#include <vtkSelectionNode.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace
{
using namespace isokd::testing;

vtkSmartPointer<vtkImageData> sphere()
{
  static vtkSmartPointer<vtkImageData> image = read(ISOKD_PROJECT_DATA_DIR "/sphere.vti");
  return image;
}

struct PickScene : Scene
{
  vtkSmartPointer<vtkVolume> volume;
  vtkNew<vtkIsoPicker> picker;
  PickScene()
  {
    window->SetSize(160, 120);
    mapper->SetInputData(sphere());
    volume = isoVolume(mapper, { { 0.0, Bone } });
    renderer->AddVolume(volume);
    frame(renderer);
    window->Render();
  }
  /// The world point of the window's depth at display pixel (x, y); false where nothing was drawn.
  bool depthPoint(int x, int y, double world[3])
  {
    const float z = window->GetZbufferDataAtPoint(x, y);
    if (!(z < 1.0f))
    {
      return false;
    }
    renderer->SetDisplayPoint(x + 0.5, y + 0.5, z);
    renderer->DisplayToWorld();
    const double* w = renderer->GetWorldPoint();
    for (int a = 0; a < 3; ++a)
    {
      world[a] = w[a] / w[3];
    }
    return true;
  }
};

double distance(const double a[3], const double b[3])
{
  return std::sqrt(vtkMath::Distance2BetweenPoints(a, b));
}

TEST(IsoPicker, PicksLieOnTheSurfaceAndOnTheDepthBuffersPoint)
{
  PickScene s;
  const double centre[3] = { 0.0, 0.0, 0.0 };
  int hits = 0;
  double worst = 0.0;
  for (int y = 2; y < 120; y += 4)
  {
    for (int x = 3; x < 160; x += 4)
    {
      double expected[3];
      const bool drawn = s.depthPoint(x, y, expected);
      const int picked = s.picker->Pick(x, y, 0.0, s.renderer);
      EXPECT_EQ(picked != 0, drawn) << x << "," << y;
      if (!picked || !drawn)
      {
        continue;
      }
      ++hits;
      double position[3], normal[3];
      s.picker->GetPickPosition(position);
      s.picker->GetPickNormal(normal);
      EXPECT_EQ(s.picker->GetVolume(), s.volume.Get());
      EXPECT_EQ(s.picker->GetMapper(), s.mapper.Get());
      EXPECT_EQ(s.picker->GetIsoSurfaceIndex(), 0);
      EXPECT_NEAR(distance(position, centre), 0.6, 4e-3); // the sampled distance field's error
      EXPECT_NEAR(vtkMath::Norm(normal), 1.0, 1e-12);
      EXPECT_GT(vtkMath::Dot(normal, position) / vtkMath::Norm(position), 0.99); // outwards, to the viewer
      int ijk[3];
      s.picker->GetCellIJK(ijk);
      double cellLo[3];
      for (int a = 0; a < 3; ++a)
      {
        cellLo[a] = sphere()->GetOrigin()[a] + ijk[a] * sphere()->GetSpacing()[a];
        EXPECT_GE(position[a], cellLo[a] - 1e-9);
        EXPECT_LE(position[a], cellLo[a] + sphere()->GetSpacing()[a] + 1e-9);
      }
      worst = std::max(worst, distance(position, expected));
    }
  }
  // The z-buffer holds the same points to its 24 bits (the depth the mapper writes).
  std::cout << hits << " picks; farthest from the z-buffer's point: " << worst << "\n";
  EXPECT_GT(hits, 40);
  EXPECT_LT(worst, 2e-3);
  EXPECT_EQ(s.mapper->GetNumberOfTreeBuilds(), 1); // one tree for all frames and picks
}

TEST(IsoPicker, NearestOfTwoVolumesAndOfOtherPropsWins)
{
  PickScene s;
  vtkNew<vtkIsoRayCastMapper> behindMapper;
  behindMapper->SetInputData(sphere());
  vtkSmartPointer<vtkVolume> behind = isoVolume(behindMapper, { { 0.0, Bone } });
  double direction[3];
  s.renderer->GetActiveCamera()->GetDirectionOfProjection(direction);
  behind->SetPosition(2.0 * direction[0], 2.0 * direction[1], 2.0 * direction[2]);
  s.renderer->AddVolume(behind);
  s.renderer->ResetCameraClippingRange();
  s.window->Render();
  ASSERT_TRUE(s.picker->Pick(80, 60, 0.0, s.renderer));
  EXPECT_EQ(s.picker->GetVolume(), s.volume.Get());
  // The front volume hidden: the one behind is picked.
  s.volume->PickableOff();
  ASSERT_TRUE(s.picker->Pick(80, 60, 0.0, s.renderer));
  EXPECT_EQ(s.picker->GetVolume(), behind.Get());
  s.volume->PickableOn();
  // An actor in front of both is picked as vtkPicker picks it.
  double eye[3];
  s.renderer->GetActiveCamera()->GetPosition(eye);
  addBall(s.renderer, { 0.5 * eye[0], 0.5 * eye[1], 0.5 * eye[2] }, 0.05, { 1.0, 0.0, 0.0 });
  s.renderer->ResetCameraClippingRange();
  s.window->Render();
  ASSERT_TRUE(s.picker->Pick(80, 60, 0.0, s.renderer));
  EXPECT_NE(vtkActor::SafeDownCast(s.picker->GetProp3D()), nullptr);
  EXPECT_EQ(s.picker->GetIsoSurfaceIndex(), -1);
}

TEST(IsoPicker, ClippingPlanesAndVolumeMatricesMoveThePick)
{
  PickScene s;
  ASSERT_TRUE(s.picker->Pick(80, 60, 0.0, s.renderer));
  double front[3];
  s.picker->GetPickPosition(front);
  // Cut away the half the camera looks at first: the pick goes to the far side of the sphere.
  double direction[3];
  s.renderer->GetActiveCamera()->GetDirectionOfProjection(direction);
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(0.0, 0.0, 0.0);
  plane->SetNormal(direction);
  s.mapper->AddClippingPlane(plane);
  s.window->Render();
  ASSERT_TRUE(s.picker->Pick(80, 60, 0.0, s.renderer));
  double back[3];
  s.picker->GetPickPosition(back);
  EXPECT_GT(vtkMath::Dot(back, direction), 0.0);
  EXPECT_LT(vtkMath::Dot(front, direction), 0.0);
  EXPECT_NEAR(vtkMath::Norm(back), 0.6, 4e-3);
  s.mapper->RemoveAllClippingPlanes();
  // A translated volume: the pick follows the surface around its new centre.
  s.volume->SetPosition(0.3, -0.2, 0.1);
  s.window->Render();
  ASSERT_TRUE(s.picker->Pick(82, 58, 0.0, s.renderer));
  double moved[3], expected[3];
  s.picker->GetPickPosition(moved);
  const double centre[3] = { 0.3, -0.2, 0.1 };
  EXPECT_NEAR(distance(moved, centre), 0.6, 4e-3);
  ASSERT_TRUE(s.depthPoint(82, 58, expected));
  EXPECT_LT(distance(moved, expected), 2e-3);
}

TEST(IsoPicker, AMissClearsTheLastPickAndEventsSeeTheExactPoint)
{
  PickScene s;
  struct Seen
  {
    int start = 0, pick = 0, end = 0;
    double position[3] = { 0.0, 0.0, 0.0 };
    vtkIsoPicker* picker = nullptr;
  } seen;
  seen.picker = s.picker;
  vtkNew<vtkCallbackCommand> observer;
  observer->SetClientData(&seen);
  observer->SetCallback(
    [](vtkObject*, unsigned long event, void* data, void*)
    {
      auto* seen = static_cast<Seen*>(data);
      seen->start += event == vtkCommand::StartPickEvent;
      seen->pick += event == vtkCommand::PickEvent;
      if (event == vtkCommand::EndPickEvent)
      {
        ++seen->end;
        seen->picker->GetPickPosition(seen->position);
      }
    });
  for (const unsigned long event : { vtkCommand::StartPickEvent, vtkCommand::PickEvent, vtkCommand::EndPickEvent })
  {
    s.picker->AddObserver(event, observer);
  }
  ASSERT_TRUE(s.picker->Pick(80, 60, 0.0, s.renderer));
  double position[3];
  s.picker->GetPickPosition(position);
  EXPECT_EQ(seen.start, 1);
  EXPECT_EQ(seen.pick, 1);
  EXPECT_EQ(seen.end, 1);
  EXPECT_EQ(distance(seen.position, position), 0.0);
  EXPECT_FALSE(s.picker->Pick(1, 1, 0.0, s.renderer)); // the background in a corner
  EXPECT_EQ(s.picker->GetProp3D(), nullptr);
  EXPECT_EQ(s.picker->GetIsoSurfaceIndex(), -1);
  double normal[3];
  s.picker->GetPickNormal(normal);
  EXPECT_EQ(vtkMath::Norm(normal), 0.0);
  EXPECT_EQ(seen.pick, 1);
  EXPECT_EQ(seen.end, 2);
}

TEST(IsoPicker, BadInputReturnsZero)
{
  {
    PickScene s; // outside the viewport
    EXPECT_FALSE(s.picker->Pick(-40, 60, 0.0, s.renderer));
    EXPECT_FALSE(s.picker->Pick(80, 500, 0.0, s.renderer));
  }
  {
    PickScene s; // no iso-values
    s.volume->GetProperty()->GetIsoSurfaceValues()->SetNumberOfContours(0);
    EXPECT_FALSE(s.picker->Pick(80, 60, 0.0, s.renderer));
  }
  {
    PickScene s; // cell data only
    vtkNew<vtkImageData> cells;
    cells->SetDimensions(4, 4, 4);
    vtkNew<vtkFloatArray> values;
    values->SetNumberOfTuples(27);
    values->FillValue(0.0f);
    cells->GetCellData()->SetScalars(values);
    s.mapper->SetInputData(cells);
    EXPECT_FALSE(s.picker->Pick(80, 60, 0.0, s.renderer));
  }
  {
    PickScene s; // an empty volume
    vtkNew<vtkImageData> empty;
    s.mapper->SetInputData(empty);
    EXPECT_FALSE(s.picker->Pick(80, 60, 0.0, s.renderer));
  }
}

/// The ids a hardware selection of the whole window reads at display pixel (x, y) for
/// `association` (cells or points): -1 where no prop is there, and the prop.
struct Selected
{
  vtkIdType id = -1;
  vtkProp* prop = nullptr;
};
std::map<std::pair<int, int>, Selected> selectAll(PickScene& s, int association)
{
  vtkNew<vtkHardwareSelector> selector;
  selector->SetRenderer(s.renderer);
  selector->SetArea(0, 0, 159, 119);
  selector->SetFieldAssociation(association);
  EXPECT_TRUE(selector->CaptureBuffers());
  std::map<std::pair<int, int>, Selected> ids;
  for (int y = 2; y < 120; y += 4)
  {
    for (int x = 3; x < 160; x += 4)
    {
      const unsigned int at[2] = { unsigned(x), unsigned(y) };
      const vtkHardwareSelector::PixelInformation info = selector->GetPixelInformation(at);
      ids[{ x, y }] = info.Valid ? Selected{ info.AttributeID, info.Prop } : Selected{};
    }
  }
  return ids;
}

TEST(IsoRayCastMapper, NamesTheKernelThatDrewTheLastFrame)
{
  // ISOKD_ISA as the test sets it (the suite may run under another), restored afterwards.
  const char* outer = std::getenv("ISOKD_ISA");
  const std::string saved = outer ? outer : "";
  unsetenv("ISOKD_ISA");
  PickScene s; // rendered once
  EXPECT_STREQ(s.mapper->GetLastKernel(), isokd::nameOf(isokd::widestInstructionSet()));
  setenv("ISOKD_ISA", "sse2", 1);
  s.window->Render();
  if (saved.empty())
  {
    unsetenv("ISOKD_ISA");
  }
  else
  {
    setenv("ISOKD_ISA", saved.c_str(), 1);
  }
  EXPECT_STREQ(s.mapper->GetLastKernel(), "sse2");
  std::ostringstream printed;
  s.mapper->Print(printed);
  EXPECT_NE(printed.str().find("LastKernel: sse2"), std::string::npos);
}

TEST(IsoPicker, HardwareSelectionReadsThePickedCellAndItsNearestGridPoint)
{
  PickScene s;
  const std::vector<unsigned char> before = grab(s.window);
  const auto cells = selectAll(s, vtkDataObject::FIELD_ASSOCIATION_CELLS);
  const auto points = selectAll(s, vtkDataObject::FIELD_ASSOCIATION_POINTS);
  int dims[3];
  sphere()->GetDimensions(dims);
  int hits = 0;
  for (const auto& [pixel, cell] : cells)
  {
    // Selected where the pixel shows the surface and the ray through its lower-left corner
    // (display point (x, y), ParaView's ray) meets it; the ids are that ray's.
    const bool shown = s.picker->Pick(pixel.first, pixel.second, 0.0, s.renderer) != 0;
    const int picked = shown && s.picker->Pick(pixel.first - 0.5, pixel.second - 0.5, 0.0, s.renderer);
    EXPECT_EQ(cell.prop != nullptr, picked != 0) << pixel.first << "," << pixel.second;
    if (!picked || !cell.prop)
    {
      continue;
    }
    ++hits;
    EXPECT_EQ(cell.prop, s.volume.Get());
    int ijk[3];
    s.picker->GetCellIJK(ijk);
    EXPECT_EQ(cell.id, ijk[0] + vtkIdType(dims[0] - 1) * (ijk[1] + vtkIdType(dims[1] - 1) * ijk[2]))
      << pixel.first << "," << pixel.second;
    // The point: a corner of that cell, within half a cell of the picked point on each axis.
    const Selected point = points.at(pixel);
    EXPECT_EQ(point.prop, s.volume.Get()) << pixel.first << "," << pixel.second;
    const vtkIdType corner[3] = { point.id % dims[0], point.id / dims[0] % dims[1], point.id / dims[0] / dims[1] };
    double position[3];
    s.picker->GetPickPosition(position);
    for (int a = 0; a < 3; ++a)
    {
      const double index = (position[a] - sphere()->GetOrigin()[a]) / sphere()->GetSpacing()[a];
      EXPECT_TRUE(corner[a] == ijk[a] || corner[a] == ijk[a] + 1);
      EXPECT_LE(std::fabs(index - double(corner[a])), 0.5 + 1e-9);
    }
  }
  EXPECT_GT(hits, 40);
  // The selection passes leave the picture as it was.
  s.window->Render();
  EXPECT_EQ(grab(s.window), before);
}

TEST(IsoPicker, HardwareSelectionSeesOtherPropsInFrontAndPickProp)
{
  PickScene s;
  double eye[3];
  s.renderer->GetActiveCamera()->GetPosition(eye);
  addBall(s.renderer, { 0.5 * eye[0], 0.5 * eye[1], 0.5 * eye[2] }, 0.05, { 1.0, 0.0, 0.0 });
  s.renderer->ResetCameraClippingRange();
  s.window->Render();
  const auto cells = selectAll(s, vtkDataObject::FIELD_ASSOCIATION_CELLS);
  EXPECT_NE(vtkActor::SafeDownCast(cells.at({ 79, 58 }).prop), nullptr); // the ball, in front
  EXPECT_EQ(cells.at({ 99, 58 }).prop, s.volume.Get());
  EXPECT_EQ(cells.at({ 3, 2 }).prop, nullptr);
  // vtkRenderer::PickProp (a selection's actor pass) finds the volume where it is drawn.
  vtkAssemblyPath* path = s.renderer->PickProp(99, 58);
  ASSERT_NE(path, nullptr);
  EXPECT_EQ(path->GetFirstNode()->GetViewProp(), s.volume.Get());
  EXPECT_EQ(s.renderer->PickProp(3, 2), nullptr);
  // A selection over a region: one node, the volume's cells under it.
  vtkNew<vtkHardwareSelector> selector;
  selector->SetRenderer(s.renderer);
  selector->SetArea(95, 50, 105, 60);
  selector->SetFieldAssociation(vtkDataObject::FIELD_ASSOCIATION_CELLS);
  vtkSmartPointer<vtkSelection> selection = vtkSmartPointer<vtkSelection>::Take(selector->Select());
  ASSERT_EQ(selection->GetNumberOfNodes(), 1u);
  vtkSelectionNode* node = selection->GetNode(0);
  EXPECT_EQ(node->GetProperties()->Get(vtkSelectionNode::PROP()), s.volume.Get());
  EXPECT_GT(node->GetSelectionList()->GetNumberOfTuples(), 3);
}

} // namespace
