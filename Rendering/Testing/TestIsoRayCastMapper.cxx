// Regression-image tests of vtkIsoRayCastMapper: one executable, one scene per test name,
// each compared with its baseline by vtkRegressionTestImage (arguments -V baseline -T dir).
//   TestIsoRayCastMapper <scene> <data dir> -V <baseline.png> -T <temporary dir>
//   TestIsoRayCastMapper bad_input|gpu_side_by_side|direction_matrix <data dir>
//   TestIsoRayCastMapper methods_distinct <data dir> <baseline dir>
//   TestIsoRayCastMapper same_as_core|stale_attached_tree <data dir> <project Data dir>
#include "MapperTestScene.h"
#include "vtkIsoSceneSettings.h"

#include <vtkCullerCollection.h>
#include <vtkPNGReader.h>
#include <vtkVolumeCollection.h>

#include <limits>

namespace
{
using namespace isokd::testing;

/// The Marschner-Lobb signal (Data/, 64^3) zoomed in: its thin rings are where the methods
/// differ (Linear and Neubauer miss segments entering and leaving on one side of the iso-value,
/// Midpoint is blocky), so each method's picture fails the others' baselines (methods_distinct).
void methodScene(Scene& s, const std::string&, int method)
{
  s.mapper->SetInputData(read(std::string(ISOKD_PROJECT_DATA_DIR) + "/marschner_lobb.vti"));
  s.mapper->SetIntersectionMethod(method);
  s.renderer->AddVolume(isoVolume(s.mapper, { { 0.5, Bone } }));
  frame(s.renderer);
  s.renderer->GetActiveCamera()->Zoom(2.5);
}

std::map<std::string, SceneBuilder> scenes()
{
  std::map<std::string, SceneBuilder> all;
  all["exact"] = [](Scene& s, const std::string& d) { methodScene(s, d, vtkIsoRayCastMapper::EXACT); };
  all["neubauer"] = [](Scene& s, const std::string& d) { methodScene(s, d, vtkIsoRayCastMapper::NEUBAUER); };
  all["linear"] = [](Scene& s, const std::string& d) { methodScene(s, d, vtkIsoRayCastMapper::LINEAR); };
  all["midpoint"] = [](Scene& s, const std::string& d) { methodScene(s, d, vtkIsoRayCastMapper::MIDPOINT); };
  all["two_surfaces"] = [](Scene& s, const std::string& d)
  {
    // Engine at 60 (blue) around 200 (red), cut open by a plane so both show.
    s.mapper->SetInputData(read(d + "/engine.vti"));
    vtkNew<vtkPlane> plane;
    plane->SetOrigin(128.0, 128.0, 64.0);
    plane->SetNormal(-1.0, -0.2, 0.0);
    s.mapper->AddClippingPlane(plane);
    s.renderer->AddVolume(isoVolume(s.mapper, { { 60.0, { 0.3, 0.6, 0.95 } }, { 200.0, { 0.95, 0.4, 0.3 } } }));
    frame(s.renderer);
  };
  all["geometry_depth"] = [](Scene& s, const std::string& d)
  {
    // A sphere piercing the surface: in front of it where nearer, hidden where behind.
    s.mapper->SetInputData(read(d + "/neghip.vti"));
    s.renderer->AddVolume(isoVolume(s.mapper, { { 40.0, Bone } }));
    addBall(s.renderer, { 32.0, 32.0, 32.0 }, 24.0, { 0.2, 0.8, 0.3 });
    frame(s.renderer);
  };
  all["clipping_plane"] = [](Scene& s, const std::string& d)
  {
    s.mapper->SetInputData(read(d + "/engine.vti"));
    vtkNew<vtkPlane> plane;
    plane->SetOrigin(128.0, 128.0, 64.0);
    plane->SetNormal(1.0, 0.3, 0.0);
    s.mapper->AddClippingPlane(plane);
    s.renderer->AddVolume(isoVolume(s.mapper, { { 120.0, Bone } }));
    frame(s.renderer);
  };
  all["parallel_projection"] = [](Scene& s, const std::string& d)
  {
    s.mapper->SetInputData(read(d + "/engine.vti"));
    s.renderer->AddVolume(isoVolume(s.mapper, { { 120.0, Bone } }));
    s.renderer->GetActiveCamera()->ParallelProjectionOn();
    frame(s.renderer, -20.0, 60.0);
  };
  all["transformed_volume"] = [](Scene& s, const std::string& d)
  {
    s.mapper->SetInputData(read(d + "/neghip.vti"));
    vtkSmartPointer<vtkVolume> volume = isoVolume(s.mapper, { { 40.0, Bone } });
    volume->SetPosition(100.0, -20.0, 5.0);
    volume->SetScale(1.0, 1.5, 0.75);
    volume->RotateZ(35.0);
    vtkNew<vtkMatrix4x4> user;
    user->SetElement(0, 1, 0.3); // a shear through UserMatrix
    volume->SetUserMatrix(user);
    s.renderer->AddVolume(volume);
    frame(s.renderer);
  };
  all["nonunit_spacing"] = [](Scene& s, const std::string& d)
  {
    s.mapper->SetInputData(read(d + "/headsq.vti"));
    s.renderer->AddVolume(isoVolume(s.mapper, { { 1150.0, Bone } }));
    frame(s.renderer, -70.0, 20.0);
  };
  all["image_sample_distance"] = [](Scene& s, const std::string& d)
  {
    s.mapper->SetInputData(read(d + "/engine.vti"));
    s.mapper->SetImageSampleDistance(2);
    s.renderer->AddVolume(isoVolume(s.mapper, { { 120.0, Bone } }));
    frame(s.renderer);
  };
  all["attached_tree"] = [](Scene& s, const std::string& d)
  {
    // The tree from vtkIsoKdTreeFilter (SAH, built for another iso-value): same picture as "exact".
    vtkNew<vtkIsoKdTreeFilter> tree;
    tree->SetInputData(read(d + "/neghip.vti"));
    tree->SetSplitMethodToSurfaceAreaHeuristic();
    tree->SetIsoValue(150.0);
    tree->Update();
    s.mapper->SetInputConnection(tree->GetOutputPort());
    s.renderer->AddVolume(isoVolume(s.mapper, { { 40.0, Bone } }));
    frame(s.renderer);
  };
  all["viewports"] = [](Scene& s, const std::string& d)
  {
    // Two renderers side by side in one window: each traces its own viewport.
    s.mapper->SetInputData(read(d + "/neghip.vti"));
    s.renderer->SetViewport(0.0, 0.0, 0.5, 1.0);
    s.renderer->AddVolume(isoVolume(s.mapper, { { 40.0, Bone } }));
    frame(s.renderer);
    vtkNew<vtkRenderer> right;
    right->SetViewport(0.5, 0.0, 1.0, 1.0);
    right->SetBackground(0.15, 0.1, 0.1);
    vtkNew<vtkIsoRayCastMapper> other;
    other->SetInputData(read(d + "/nucleon.vti"));
    right->AddVolume(isoVolume(other, { { 100.0, { 0.4, 0.9, 0.5 } } }));
    s.window->AddRenderer(right);
    frame(right, 10.0, -40.0);
  };
  all["cropping_cross"] = [](Scene& s, const std::string& d)
  {
    // Cropping with the Cross flags: five of the 27 regions per slab remain.
    s.mapper->SetInputData(read(d + "/engine.vti"));
    s.mapper->CroppingOn();
    s.mapper->SetCroppingRegionPlanes(60.0, 190.0, 60.0, 190.0, 30.0, 100.0);
    s.mapper->SetCroppingRegionFlagsToCross();
    s.renderer->AddVolume(isoVolume(s.mapper, { { 120.0, Bone } }));
    frame(s.renderer);
  };
  all["shadows_ao"] = [](Scene& s, const std::string& d)
  {
    // Engine under a directional light from above, with its shadows and 8 ambient-occlusion rays.
    s.mapper->SetInputData(read(d + "/engine.vti"));
    s.mapper->ShadowsOn();
    s.mapper->SetAmbientOcclusionSamples(8);
    s.renderer->AddVolume(isoVolume(s.mapper, { { 120.0, Bone } }));
    frame(s.renderer);
    vtkNew<vtkLight> sun;
    sun->SetLightTypeToSceneLight();
    sun->SetPosition(128.0 + 0.3 * 500.0, 128.0 + 0.5 * 500.0, 64.0 + 500.0);
    sun->SetFocalPoint(128.0, 128.0, 64.0);
    s.renderer->AutomaticLightCreationOff();
    s.renderer->AddLight(sun);
  };
  all["scene_lights"] = [](Scene& s, const std::string& d)
  {
    // A red spot light from the left and a blue point light from above instead of the headlight.
    s.mapper->SetInputData(read(d + "/neghip.vti"));
    s.renderer->AddVolume(isoVolume(s.mapper, { { 40.0, Bone } }));
    frame(s.renderer);
    vtkNew<vtkLight> spot;
    spot->SetLightTypeToSceneLight();
    spot->SetPositional(true);
    spot->SetPosition(-80.0, 32.0, 32.0);
    spot->SetFocalPoint(32.0, 32.0, 32.0);
    spot->SetConeAngle(25.0);
    spot->SetColor(1.0, 0.3, 0.3);
    vtkNew<vtkLight> lamp;
    lamp->SetLightTypeToSceneLight();
    lamp->SetPositional(true);
    lamp->SetPosition(32.0, 140.0, 32.0);
    lamp->SetFocalPoint(32.0, 32.0, 32.0);
    lamp->SetConeAngle(90.0);
    lamp->SetColor(0.4, 0.5, 1.0);
    s.renderer->AutomaticLightCreationOff();
    s.renderer->AddLight(spot);
    s.renderer->AddLight(lamp);
  };
  all["two_volumes_depth"] = [](Scene& s, const std::string& d)
  {
    // Two interpenetrating volumes: the second is traced against the depth the first wrote.
    vtkSmartPointer<vtkImageData> image = read(d + "/neghip.vti");
    s.mapper->SetInputData(image);
    s.renderer->AddVolume(isoVolume(s.mapper, { { 40.0, Bone } }));
    vtkNew<vtkIsoRayCastMapper> second;
    second->SetInputData(image);
    vtkSmartPointer<vtkVolume> moved = isoVolume(second, { { 40.0, { 0.4, 0.6, 0.95 } } });
    moved->SetPosition(18.0, 10.0, -12.0);
    s.renderer->AddVolume(moved);
    frame(s.renderer);
  };
  return all;
}

/// Pixels of the window whose colour differs from the PNG `baseline` by more than 30 of 255 in
/// some channel. VTK's image comparison forgives thin differences (it allows shifts and
/// averages), which is all that tells Exact, Neubauer and Linear apart; this count does not.
int strongPixelDifferences(vtkRenderWindow* window, const std::string& baseline)
{
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(baseline.c_str());
  reader->Update();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->Update();
  vtkImageData* expected = reader->GetOutput();
  vtkImageData* actual = grab->GetOutput();
  int de[3], da[3];
  expected->GetDimensions(de);
  actual->GetDimensions(da);
  if (de[0] != da[0] || de[1] != da[1] || expected->GetNumberOfScalarComponents() < 3)
  {
    return da[0] * da[1];
  }
  int count = 0;
  for (int y = 0; y < da[1]; ++y)
  {
    for (int x = 0; x < da[0]; ++x)
    {
      const auto* e = static_cast<unsigned char*>(expected->GetScalarPointer(x, y, 0));
      const auto* a = static_cast<unsigned char*>(actual->GetScalarPointer(x, y, 0));
      count += std::abs(int(e[0]) - int(a[0])) > 30 || std::abs(int(e[1]) - int(a[1])) > 30 ||
        std::abs(int(e[2]) - int(a[2])) > 30;
    }
  }
  return count;
}

/// At most this many strongly different pixels (0.05% of the 300x300 window) for a method scene.
constexpr int MethodSceneTolerance = 45;

/// The method scenes must tell the methods apart: each method's picture passes its own
/// baseline's strict pixel count and fails every other method's (else a mapper drawing the
/// wrong method would pass the scene tests, as happened before same_as_core existed).
int methodsDistinct(const std::string& data, const std::string& baselines)
{
  const std::pair<const char*, int> methods[] = { { "exact", vtkIsoRayCastMapper::EXACT },
    { "neubauer", vtkIsoRayCastMapper::NEUBAUER }, { "linear", vtkIsoRayCastMapper::LINEAR },
    { "midpoint", vtkIsoRayCastMapper::MIDPOINT } };
  bool ok = true;
  for (const auto& [drawn, method] : methods)
  {
    Scene s;
    methodScene(s, data, method);
    s.window->Render();
    for (const auto& [baseline, other] : methods)
    {
      const int differences = strongPixelDifferences(s.window, baselines + "/" + baseline + ".png");
      const bool passes = differences <= MethodSceneTolerance;
      std::cout << drawn << " against the " << baseline << " baseline: " << differences
                << " strongly different pixels, " << (passes ? "passes" : "fails") << "\n";
      ok = ok && passes == (method == other);
    }
  }
  return ok ? 0 : 1;
}

/// Bad input: each case reports an error through vtkErrorMacro (or a warning, for matrices
/// that cannot be traced) and draws nothing; no crash, no hang.
int badInput()
{
  struct Errors : vtkCommand
  {
    static Errors* New() { return new Errors; }
    void Execute(vtkObject*, unsigned long, void* data) override { text += static_cast<const char*>(data); }
    std::string text;
  };
  auto attempt = [](const std::function<void(Scene&)>& setUp, const char* expected)
  {
    Scene s;
    vtkNew<Errors> errors;
    s.mapper->AddObserver(vtkCommand::ErrorEvent, errors);
    s.mapper->AddObserver(vtkCommand::WarningEvent, errors);
    setUp(s);
    s.renderer->ResetCamera();
    s.window->Render();
    if (errors->text.find(expected) == std::string::npos)
    {
      std::cerr << "expected an error with '" << expected << "', got: " << errors->text << "\n";
      return false;
    }
    return true;
  };
  auto volumeOf = [](Scene& s, vtkImageData* image)
  {
    s.mapper->SetInputData(image);
    s.renderer->AddVolume(isoVolume(s.mapper, { { 0.5, Bone } }));
  };
  vtkNew<vtkImageData> noScalars;
  noScalars->SetDimensions(4, 4, 4);
  vtkNew<vtkImageData> flat;
  flat->SetDimensions(8, 8, 1);
  flat->AllocateScalars(VTK_FLOAT, 1);
  vtkNew<vtkImageData> cells;
  cells->SetDimensions(4, 4, 4);
  vtkNew<vtkFloatArray> cellValues;
  cellValues->SetNumberOfTuples(27);
  cells->GetCellData()->SetScalars(cellValues);
  vtkNew<vtkImageData> fine;
  fine->SetDimensions(4, 4, 4);
  fine->AllocateScalars(VTK_FLOAT, 1);
  bool ok = attempt([&](Scene& s) { volumeOf(s, noScalars); }, "no point scalars");
  ok = attempt([&](Scene& s) { volumeOf(s, flat); }, "at least 2") && ok;
  ok = attempt([&](Scene& s) { volumeOf(s, cells); }, "cell data") && ok;
  // Singular or NaN volume matrices once gave NaN rays that walked forever. (The renderer's
  // cullers would skip such a volume; without them the mapper itself must refuse it.)
  for (const double value : { 0.0, std::numeric_limits<double>::quiet_NaN() })
  {
    ok = attempt(
           [&](Scene& s)
           {
             volumeOf(s, fine);
             s.renderer->GetCullers()->RemoveAllItems();
             vtkNew<vtkMatrix4x4> matrix;
             matrix->SetElement(1, 1, value);
             vtkVolume::SafeDownCast(s.renderer->GetVolumes()->GetItemAsObject(0))->SetUserMatrix(matrix);
           },
           "singular or not finite") &&
      ok;
  }
  // A projective matrix (w != 1) was once traced as if it were affine.
  ok = attempt(
         [&](Scene& s)
         {
           volumeOf(s, fine);
           s.renderer->GetCullers()->RemoveAllItems();
           vtkNew<vtkMatrix4x4> matrix;
           matrix->SetElement(3, 3, 2.0);
           vtkVolume::SafeDownCast(s.renderer->GetVolumes()->GetItemAsObject(0))->SetUserMatrix(matrix);
         },
         "projective") &&
    ok;
  ok = attempt(
         [&](Scene& s)
         {
           volumeOf(s, fine);
           s.mapper->SetBlendModeToComposite();
         },
         "IsoSurface") &&
    ok;
  return ok ? 0 : 1;
}
/// The mapper parses an attached tree once and reuses it; scalars modified in place make it
/// stale: refused with one warning (not one per frame), the mapper builds its own tree and draws
/// the changed surface; the filter's next update attaches a fresh tree, used for the same picture.
int staleAttachedTree(const std::string& projectData)
{
  struct Warnings : vtkCommand
  {
    static Warnings* New() { return new Warnings; }
    void Execute(vtkObject*, unsigned long, void*) override { ++count; }
    int count = 0;
  };
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName((projectData + "/sphere.vti").c_str());
  vtkNew<vtkIsoKdTreeFilter> tree;
  tree->SetInputConnection(reader->GetOutputPort());
  Scene scene;
  vtkNew<Warnings> warnings;
  scene.mapper->AddObserver(vtkCommand::WarningEvent, warnings);
  scene.mapper->SetInputConnection(tree->GetOutputPort());
  scene.renderer->AddVolume(isoVolume(scene.mapper, { { 0.0, Bone } }));
  frame(scene.renderer);
  scene.window->Render();
  scene.window->Render();
  const vtkIdType before = scene.mapper->GetLastHits();
  bool ok = scene.mapper->GetLastUsedAttachedTree() && scene.mapper->GetNumberOfTreeBuilds() == 0;
  vtkDataArray* scalars = tree->GetOutput()->GetPointData()->GetScalars();
  for (vtkIdType n = 0; n < scalars->GetNumberOfTuples(); ++n)
  {
    scalars->SetTuple1(n, scalars->GetTuple1(n) - 0.2); // a larger sphere, radius 0.8
  }
  scalars->Modified();
  scene.window->Render();
  scene.window->Render();
  const vtkIdType changed = scene.mapper->GetLastHits();
  ok = ok && !scene.mapper->GetLastUsedAttachedTree() && scene.mapper->GetNumberOfTreeBuilds() == 1 &&
    warnings->count == 1 && changed > before;
  std::cout << "stale tree: " << warnings->count << " warning(s), own builds " << scene.mapper->GetNumberOfTreeBuilds()
            << ", hits " << before << " -> " << scene.mapper->GetLastHits() << "\n";
  tree->Modified(); // the filter runs again on the changed scalars (shared with the reader): a fresh tree
  scene.window->Render();
  ok = ok && scene.mapper->GetLastUsedAttachedTree() && scene.mapper->GetLastHits() == changed;
  std::cout << "after the filter ran again: attached tree used " << scene.mapper->GetLastUsedAttachedTree() << ", hits "
            << scene.mapper->GetLastHits() << "\n";
  return ok ? 0 : 1;
}
/// A window's later frames (the compositor replaces the contents of its textures when the traced
/// region keeps its size) equal the same frames drawn first in a fresh window. A ball of
/// polygons cuts the surfaces, so the window depths show in the picture too.
int framesInARow(const std::string& projectData)
{
  vtkSmartPointer<vtkImageData> sphere = read(projectData + "/sphere.vti");
  auto set = [&](Scene& scene)
  {
    vtkSmartPointer<vtkVolume> volume = isoVolume(scene.mapper, { { 0.0, Bone } });
    scene.renderer->AddVolume(volume);
    addBall(scene.renderer, { 0.35, 0.2, 0.3 }, 0.35, { 0.2, 0.5, 0.9 });
    scene.mapper->SetInputData(sphere);
    frame(scene.renderer);
    return volume;
  };
  auto drawn = [&](Scene& scene, vtkVolume* volume, double iso)
  {
    volume->GetProperty()->GetIsoSurfaceValues()->SetValue(0, iso);
    scene.window->Render();
    return grab(scene.window);
  };
  Scene kept;
  vtkSmartPointer<vtkVolume> keptVolume = set(kept);
  bool ok = true;
  std::vector<unsigned char> previous = drawn(kept, keptVolume, 0.0);
  for (const double iso : { -0.2, 0.15, 0.0 })
  {
    const std::vector<unsigned char> later = drawn(kept, keptVolume, iso);
    Scene fresh;
    vtkSmartPointer<vtkVolume> freshVolume = set(fresh);
    const bool same = later == drawn(fresh, freshVolume, iso), changed = later != previous;
    std::cout << "iso " << iso << ": later frame " << (same ? "equals" : "DIFFERS FROM") << " a fresh window's, "
              << (changed ? "changed" : "UNCHANGED") << " from the frame before\n";
    ok = ok && same && changed;
    previous = later;
  }
  return ok ? 0 : 1;
}
/// When the mapper may skip reading the z-buffer: nothing else in the renderer draws geometry.
int aloneInRendererRules()
{
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkIsoRayCastMapper> mapper;
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  renderer->AddVolume(volume);
  bool ok = isokd::vtk::aloneInRenderer(renderer, volume, mapper);
  // An actor with no geometry (ParaView keeps such actors visible) draws nothing.
  vtkNew<vtkPolyDataMapper> emptyMapper;
  vtkNew<vtkPolyData> empty;
  emptyMapper->SetInputData(empty);
  vtkNew<vtkActor> emptyActor;
  emptyActor->SetMapper(emptyMapper);
  renderer->AddActor(emptyActor);
  ok = ok && isokd::vtk::aloneInRenderer(renderer, volume, mapper);
  // An outer volume drawn through ours (ParaView's vtkPVLODVolume holds the volume it renders).
  vtkNew<vtkVolume> outer;
  outer->SetMapper(mapper);
  renderer->AddVolume(outer);
  ok = ok && isokd::vtk::aloneInRenderer(renderer, volume, mapper);
  // A sphere: its depths must be read; hidden, it draws nothing again.
  vtkNew<vtkSphereSource> sphere;
  vtkNew<vtkPolyDataMapper> sphereMapper;
  sphereMapper->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> sphereActor;
  sphereActor->SetMapper(sphereMapper);
  renderer->AddActor(sphereActor);
  ok = ok && !isokd::vtk::aloneInRenderer(renderer, volume, mapper);
  sphereActor->VisibilityOff();
  ok = ok && isokd::vtk::aloneInRenderer(renderer, volume, mapper);
  // Another volume of another mapper, or a depth buffer kept from before.
  vtkNew<vtkIsoRayCastMapper> otherMapper;
  outer->SetMapper(otherMapper);
  ok = ok && !isokd::vtk::aloneInRenderer(renderer, volume, mapper);
  outer->SetMapper(mapper);
  renderer->PreserveDepthBufferOn();
  ok = ok && !isokd::vtk::aloneInRenderer(renderer, volume, mapper);
  std::cout << "alone-in-renderer rules: " << (ok ? "as expected" : "WRONG") << "\n";
  return ok ? 0 : 1;
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc < 3)
  {
    std::cerr << "usage: TestIsoRayCastMapper <scene> <data dir> -V <baseline> -T <dir>\n";
    return 1;
  }
  const std::string name = argv[1], data = argv[2];
  // These need only the project's own Data/ (or nothing): they run everywhere.
  if (name == "bad_input")
  {
    return badInput();
  }
  if (name == "stale_attached_tree")
  {
    return argc > 3 ? staleAttachedTree(argv[3]) : 1;
  }
  if (name == "same_as_core")
  {
    return argc > 3 ? sameAsCore(argv[3]) : 1;
  }
  if (name == "frames_in_a_row")
  {
    return argc > 3 ? framesInARow(argv[3]) : 1;
  }
  if (name == "alone_in_renderer")
  {
    return aloneInRendererRules();
  }
  if (name == "tie_rule_coverage")
  {
    return tieRuleCoverage();
  }
  if (name == "translucent_gpu")
  {
    return translucentAgainstGpuMapper();
  }
  if (name == "methods_distinct")
  {
    return argc > 3 ? methodsDistinct(data, argv[3]) : 1;
  }
  if (!std::filesystem::exists(data + "/engine.vti"))
  {
    if (std::getenv("CI"))
    {
      std::cerr << "CI is set but " << data << " is missing\n";
      return 1;
    }
    std::cout << "skipped: " << data << " not found\n";
    return 77; // ctest SKIP_RETURN_CODE
  }
  if (name == "gpu_side_by_side")
  {
    return sideBySideWithGpuMapper(data);
  }
  if (name == "direction_matrix")
  {
    return directionMatrix(data);
  }
  auto all = scenes();
  if (!all.count(name))
  {
    std::cerr << "unknown scene " << name << "\n";
    return 1;
  }
  Scene scene;
  all[name](scene, data);
  scene.window->Render();
  if (name == "attached_tree" &&
    (!scene.mapper->GetLastUsedAttachedTree() || scene.mapper->GetNumberOfTreeBuilds() != 0))
  {
    std::cerr << "the mapper did not use the attached tree (or built one of its own)\n";
    return 1;
  }
  const int result = vtkRegressionTestImage(scene.window);
  if (name == "exact" || name == "neubauer" || name == "linear" || name == "midpoint")
  {
    // VTK's comparison cannot see a method swap here (methods_distinct): count pixels too.
    for (int n = 1; n + 1 < argc; ++n)
    {
      if (std::string(argv[n]) == "-V")
      {
        const int differences = strongPixelDifferences(scene.window, argv[n + 1]);
        std::cout << differences << " strongly different pixels (at most " << MethodSceneTolerance << ")\n";
        if (differences > MethodSceneTolerance)
        {
          return 1;
        }
      }
    }
  }
  return result == vtkRegressionTester::PASSED ? 0 : 1;
}
