// Regression-image tests of vtkIsoRayCastMapper: one executable, one scene per test name,
// each compared with its baseline by vtkRegressionTestImage (arguments -V baseline -T dir).
//   TestIsoRayCastMapper <scene> <data dir> -V <baseline.png> -T <temporary dir>
#include "vtkIsoKdTreeFilter.h"
#include "vtkIsoRayCastMapper.h"

#include "isokd/RayCaster.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkContourValues.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkLight.h>
#include <vtkMath.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkOpenGLGPUVolumeRayCastMapper.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRegressionTestImage.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLImageDataReader.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <tuple>

namespace
{
vtkSmartPointer<vtkImageData> read(const std::string& path)
{
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}

/// A volume of `image` showing `isoValues` (one colour each) through `mapper`.
vtkSmartPointer<vtkVolume> isoVolume(
  vtkVolumeMapper* mapper, const std::vector<std::pair<double, std::array<double, 3>>>& isoValues)
{
  vtkNew<vtkVolumeProperty> property;
  vtkNew<vtkColorTransferFunction> colors;
  vtkNew<vtkPiecewiseFunction> opacity;
  for (std::size_t n = 0; n < isoValues.size(); ++n)
  {
    property->GetIsoSurfaceValues()->SetValue(int(n), isoValues[n].first);
    colors->AddRGBPoint(isoValues[n].first, isoValues[n].second[0], isoValues[n].second[1], isoValues[n].second[2]);
    opacity->AddPoint(isoValues[n].first, 1.0);
  }
  property->SetColor(colors);
  property->SetScalarOpacity(opacity);
  property->ShadeOn();
  property->SetInterpolationTypeToLinear();
  property->SetAmbient(0.1);
  property->SetDiffuse(0.7);
  property->SetSpecular(0.3);
  property->SetSpecularPower(20.0);
  mapper->SetBlendModeToIsoSurface();
  auto volume = vtkSmartPointer<vtkVolume>::New();
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  return volume;
}

void frame(vtkRenderer* renderer, double elevation = 30.0, double azimuth = 30.0)
{
  renderer->ResetCamera();
  renderer->GetActiveCamera()->Elevation(elevation);
  renderer->GetActiveCamera()->Azimuth(azimuth);
  renderer->GetActiveCamera()->OrthogonalizeViewUp();
  renderer->ResetCameraClippingRange();
}

struct Scene
{
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkIsoRayCastMapper> mapper;
  Scene()
  {
    window->SetOffScreenRendering(1);
    window->SetSize(300, 300);
    window->SetMultiSamples(0);
    window->AddRenderer(renderer);
    renderer->SetBackground(0.1, 0.1, 0.15);
    mapper->SetNumberOfThreads(2);
  }
};

using SceneBuilder = std::function<void(Scene&, const std::string& data)>;

const std::array<double, 3> Bone{ 0.95, 0.9, 0.8 };

void methodScene(Scene& s, const std::string& data, int method)
{
  s.mapper->SetInputData(read(data + "/neghip.vti"));
  s.mapper->SetIntersectionMethod(method);
  s.renderer->AddVolume(isoVolume(s.mapper, { { 40.0, Bone } }));
  frame(s.renderer);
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
    vtkNew<vtkSphereSource> ball;
    ball->SetCenter(32.0, 32.0, 32.0);
    ball->SetRadius(24.0);
    ball->SetThetaResolution(48);
    ball->SetPhiResolution(48);
    vtkNew<vtkPolyDataMapper> ballMapper;
    ballMapper->SetInputConnection(ball->GetOutputPort());
    vtkNew<vtkActor> actor;
    actor->SetMapper(ballMapper);
    actor->GetProperty()->SetColor(0.2, 0.8, 0.3);
    s.renderer->AddActor(actor);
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

/// Bad input: each case reports an error through vtkErrorMacro and draws nothing; no crash.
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
/// The window's pixels as RGB bytes.
std::vector<unsigned char> grab(vtkRenderWindow* window)
{
  vtkNew<vtkWindowToImageFilter> grabber;
  grabber->SetInput(window);
  grabber->SetInputBufferTypeToRGB();
  grabber->ReadFrontBufferOff();
  grabber->Update();
  auto* pixels = vtkUnsignedCharArray::SafeDownCast(grabber->GetOutput()->GetPointData()->GetScalars());
  return std::vector<unsigned char>(pixels->GetPointer(0), pixels->GetPointer(0) + pixels->GetNumberOfValues());
}

/// The same scene through vtkOpenGLGPUVolumeRayCastMapper (iso blend, sample distance 0.1
/// voxel) and through vtkIsoRayCastMapper. By construction they differ (the GPU mapper samples
/// the ray and shades with its own gradient estimate; we intersect exactly and shade with the
/// analytic trilinear gradient), so the comparison is on coverage: the pixels that show the
/// surface may differ only along silhouettes and thin features the sampler misses (measured
/// here: 0.009% of the pixels, i.e. 8 of 90,000; bound 0.1%, about 3 silhouette pixels in a
/// thousand); where both show it, the mean grey level may differ by their different shading
/// (measured 3.8% of the range; bound 6%). With the midpoint method instead of the exact one,
/// the coverage differs on 0.6% of the pixels and the test fails.
int sideBySideWithGpuMapper(const std::string& data)
{
  Scene scene;
  vtkSmartPointer<vtkImageData> image = read(data + "/engine.vti");
  scene.mapper->SetInputData(image);
  vtkSmartPointer<vtkVolume> volume = isoVolume(scene.mapper, { { 120.0, Bone } });
  scene.renderer->SetBackground(0.0, 0.0, 0.0);
  scene.renderer->AddVolume(volume);
  frame(scene.renderer);
  scene.window->Render();
  const std::vector<unsigned char> ours = grab(scene.window);
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> gpu;
  gpu->SetInputData(image);
  gpu->SetBlendModeToIsoSurface();
  gpu->SetAutoAdjustSampleDistances(0);
  gpu->SetSampleDistance(0.1);
  volume->SetMapper(gpu);
  scene.window->Render();
  const std::vector<unsigned char> theirs = grab(scene.window);
  std::size_t pixels = ours.size() / 3, coverageDiffers = 0, both = 0;
  double greyDifference = 0.0;
  for (std::size_t p = 0; p < pixels; ++p)
  {
    const int a = ours[3 * p] + ours[3 * p + 1] + ours[3 * p + 2];
    const int b = theirs[3 * p] + theirs[3 * p + 1] + theirs[3 * p + 2];
    if ((a > 0) != (b > 0))
    {
      ++coverageDiffers;
    }
    else if (a > 0)
    {
      ++both;
      greyDifference += std::abs(a - b) / (3.0 * 255.0);
    }
  }
  const double coverage = double(coverageDiffers) / double(pixels), grey = greyDifference / double(both);
  std::cout << "GPU mapper vs vtkIsoRayCastMapper: coverage differs on " << 100.0 * coverage
            << "% of pixels; mean grey difference " << 100.0 * grey << "% over " << both << " pixels\n";
  return coverage < 0.001 && grey < 0.06 && both > pixels / 10 ? 0 : 1;
}
/// What the mapper drew for one intersection method, beside Core's ray caster on the same
/// camera: hits, intersect calls and, over the pixels both hit, the largest difference between
/// the window depth the mapper wrote and the depth of Core's hit.
struct MethodComparison
{
  vtkIdType hits = 0, coreHits = 0, calls = 0, coreCalls = 0;
  double depthError = 0.0;
  vtkIdType depthPixels = 0;    // pixels both hit, where the depths were compared
  std::vector<float> coreDepth; // window depth of Core's hits (1 where none)
};

MethodComparison compareWithCore(vtkImageData* image, double iso, int method, isokd::IntersectionMethod coreMethod)
{
  Scene scene;
  scene.mapper->SetInputData(image);
  scene.mapper->SetIntersectionMethod(method);
  scene.renderer->AddVolume(isoVolume(scene.mapper, { { iso, Bone } }));
  frame(scene.renderer);
  scene.window->Render();
  const int width = scene.window->GetSize()[0], height = scene.window->GetSize()[1];
  std::vector<float> drawn(std::size_t(width) * height);
  scene.window->GetZbufferData(0, 0, width - 1, height - 1, drawn.data());

  vtkCamera* view = scene.renderer->GetActiveCamera();
  isokd::Camera camera;
  camera.position = glm::dvec3(view->GetPosition()[0], view->GetPosition()[1], view->GetPosition()[2]);
  camera.focalPoint = glm::dvec3(view->GetFocalPoint()[0], view->GetFocalPoint()[1], view->GetFocalPoint()[2]);
  camera.viewUp = glm::dvec3(view->GetViewUp()[0], view->GetViewUp()[1], view->GetViewUp()[2]);
  camera.viewAngle = view->GetViewAngle();
  isokd::RenderSettings settings;
  settings.width = width;
  settings.height = height;
  settings.surfaces.push_back({ iso, glm::dvec3(1.0) });
  settings.method = coreMethod;
  isokd::VolumeView volume;
  volume.scalars = image->GetPointData()->GetScalars()->GetVoidPointer(0);
  volume.type = isokd::ScalarType::Float32;
  volume.dimensions = { image->GetDimensions()[0], image->GetDimensions()[1], image->GetDimensions()[2] };
  volume.spacing = glm::dvec3(image->GetSpacing()[0], image->GetSpacing()[1], image->GetSpacing()[2]);
  volume.origin = glm::dvec3(image->GetOrigin()[0], image->GetOrigin()[1], image->GetOrigin()[2]);
  const isokd::RenderResult core =
    isokd::render(volume, { isokd::Acceleration::None, nullptr, nullptr }, camera, settings);

  MethodComparison c;
  c.hits = scene.mapper->GetLastHits();
  c.calls = scene.mapper->GetLastIntersectCalls();
  c.coreHits = core.statistics.hits;
  c.coreCalls = core.statistics.counters.intersectCalls;
  vtkMatrix4x4* worldToClip = view->GetCompositeProjectionTransformMatrix(1.0, -1.0, 1.0);
  const isokd::RayGenerator rays(camera, width, height);
  c.coreDepth.assign(drawn.size(), 1.0f);
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      const std::size_t p = std::size_t(y) * width + x;
      if (core.image.surface[p] < 0)
      {
        continue;
      }
      const isokd::Ray ray = rays.ray(x, y);
      const glm::dvec3 hit = ray.origin + double(core.image.depth[p]) * ray.direction;
      double world[4] = { hit.x, hit.y, hit.z, 1.0 }, clip[4];
      worldToClip->MultiplyPoint(world, clip);
      c.coreDepth[p] = float(0.5 * clip[2] / clip[3] + 0.5);
      if (drawn[p] < 1.0f)
      {
        ++c.depthPixels;
        c.depthError = std::max(c.depthError, std::abs(double(drawn[p]) - c.coreDepth[p]));
      }
    }
  }
  return c;
}

/// Every method of the mapper traces what Core's ray caster traces with that method (hits,
/// intersect calls and depth per pixel), on Data/sphere.vti and on one saddle cell where the
/// methods' hit depths differ widely; the exact sphere also has the analytic silhouette:
/// pi r^2 hit pixels for r = tan(asin(R / d)) / tan(angle / 2) * height / 2.
int sameAsCore(const std::string& projectData)
{
  vtkSmartPointer<vtkImageData> sphere = read(projectData + "/sphere.vti");
  vtkNew<vtkImageData> saddle; // one cell: f = x + y + z - 2 (xy + yz + zx) + 4 xyz on the unit cube
  saddle->SetDimensions(2, 2, 2);
  saddle->AllocateScalars(VTK_FLOAT, 1);
  const float corners[8] = { 0.0f, 1.0f, 1.0f, 0.0f, 1.0f, 0.0f, 0.0f, 1.0f };
  std::copy(corners, corners + 8, static_cast<float*>(saddle->GetScalarPointer()));
  const int methods[] = { vtkIsoRayCastMapper::EXACT, vtkIsoRayCastMapper::NEUBAUER, vtkIsoRayCastMapper::LINEAR,
    vtkIsoRayCastMapper::MIDPOINT };
  const isokd::IntersectionMethod core[] = { isokd::IntersectionMethod::Exact, isokd::IntersectionMethod::Neubauer,
    isokd::IntersectionMethod::Linear, isokd::IntersectionMethod::Midpoint };
  bool ok = true;
  for (const auto& [name, image, iso] :
    { std::tuple<const char*, vtkImageData*, double>{ "sphere", sphere, 0.0 }, { "saddle cell", saddle, 0.3 } })
  {
    std::vector<MethodComparison> results;
    for (int m = 0; m < 4; ++m)
    {
      const MethodComparison c = compareWithCore(image, iso, methods[m], core[m]);
      const bool same =
        c.hits == c.coreHits && c.calls == c.coreCalls && c.depthPixels == c.coreHits && c.depthError < 1e-5;
      std::cout << name << ", " << isokd::intersectionMethodName(core[m]) << ": mapper " << c.hits << " hits, "
                << c.calls << " intersect calls; Core " << c.coreHits << ", " << c.coreCalls << "; depth on "
                << c.depthPixels << " pixels, largest difference " << c.depthError << (same ? "" : "  DIFFERENT")
                << "\n";
      ok = ok && same;
      results.push_back(c);
    }
    // The comparison must tell the methods apart: their depths differ somewhere.
    for (int a = 0; a < 4; ++a)
    {
      for (int b = a + 1; b < 4; ++b)
      {
        double apart = 0.0;
        for (std::size_t p = 0; p < results[a].coreDepth.size(); ++p)
        {
          apart = std::max(apart, std::abs(double(results[a].coreDepth[p]) - results[b].coreDepth[p]));
        }
        if (std::string(name) == "saddle cell" && !(apart > 1e-3))
        {
          std::cout << "methods " << a << " and " << b << " draw the same depths: the check cannot tell them apart\n";
          ok = false;
        }
      }
    }
    if (std::string(name) == "sphere")
    {
      Scene scene; // the camera of compareWithCore
      scene.renderer->AddVolume(isoVolume(scene.mapper, { { 0.0, Bone } }));
      scene.mapper->SetInputData(sphere);
      frame(scene.renderer);
      vtkCamera* view = scene.renderer->GetActiveCamera();
      const double* position = view->GetPosition();
      const double distance =
        std::sqrt(position[0] * position[0] + position[1] * position[1] + position[2] * position[2]);
      const double radius = std::tan(std::asin(0.6 / distance)) /
        std::tan(vtkMath::RadiansFromDegrees(view->GetViewAngle() / 2.0)) * scene.window->GetSize()[1] / 2.0;
      const double measured = std::sqrt(double(results[0].hits) / vtkMath::Pi());
      std::cout << "sphere silhouette radius: " << measured << " px, analytic " << radius << " px\n";
      ok = ok && std::abs(measured - radius) < 1.0;
    }
  }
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
  if (name == "bad_input")
  {
    return badInput();
  }
  if (name == "same_as_core")
  {
    return argc > 3 ? sameAsCore(argv[3]) : 1;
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
  return result == vtkRegressionTester::PASSED ? 0 : 1;
}
