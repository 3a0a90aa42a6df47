// vtkIsoRayCastMapper against references: VTK's GPU mapper in iso-surface mode on the same
// scene, and Core's ray caster (every method: hits, intersect calls, depth per pixel) plus the
// analytic silhouette of a sphere.
#include "MapperTestScene.h"

#include <vtkFlyingEdges3D.h>
#include <vtkTransform.h>

namespace isokd::testing
{
/// The same scene through vtkOpenGLGPUVolumeRayCastMapper (iso blend, sample distance 0.1
/// voxel) and through vtkIsoRayCastMapper. By construction they differ (the GPU mapper samples
/// the ray and shades with its own gradient estimate; we intersect exactly and shade with the
/// analytic trilinear gradient), so the comparison is on coverage: the pixels that show the
/// surface may differ only along silhouettes and thin features the sampler misses (measured
/// here: 0.009% of the pixels, i.e. 8 of 90,000; bound 0.1%, about 3 silhouette pixels in a
/// thousand); where both show it, the mean grey level may differ by their different shading
/// (measured 3.8% of the range; bound 6%). With the midpoint method instead of the exact one,
/// the coverage differs on 0.6% of the pixels and the test fails.
namespace
{
/// Where two pictures on a black background differ in coverage (a pixel drawn in one only),
/// and the mean grey difference where both are drawn.
struct Coverage
{
  double differs = 0.0, grey = 0.0;
  std::size_t both = 0, pixels = 0;
};
Coverage compareCoverage(const std::vector<unsigned char>& ours, const std::vector<unsigned char>& theirs)
{
  Coverage c;
  c.pixels = ours.size() / 3;
  std::size_t differs = 0;
  for (std::size_t p = 0; p < c.pixels; ++p)
  {
    const int a = ours[3 * p] + ours[3 * p + 1] + ours[3 * p + 2];
    const int b = theirs[3 * p] + theirs[3 * p + 1] + theirs[3 * p + 2];
    if ((a > 0) != (b > 0))
    {
      ++differs;
    }
    else if (a > 0)
    {
      ++c.both;
      c.grey += std::abs(a - b) / (3.0 * 255.0);
    }
  }
  c.differs = double(differs) / double(c.pixels);
  c.grey /= double(c.both);
  return c;
}

/// The GPU mapper (iso blend, sample distance 0.1 voxel) in place of the volume's mapper.
std::vector<unsigned char> renderWithGpuMapper(Scene& scene, vtkVolume* volume, vtkImageData* image)
{
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> gpu;
  gpu->SetInputData(image);
  gpu->SetBlendModeToIsoSurface();
  gpu->SetAutoAdjustSampleDistances(0);
  gpu->SetSampleDistance(0.1);
  vtkSmartPointer<vtkAbstractVolumeMapper> ours = volume->GetMapper();
  volume->SetMapper(gpu);
  scene.window->Render();
  std::vector<unsigned char> pixels = grab(scene.window);
  volume->SetMapper(ours);
  return pixels;
}
} // namespace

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
  const Coverage c = compareCoverage(grab(scene.window), renderWithGpuMapper(scene, volume, image));
  std::cout << "GPU mapper vs vtkIsoRayCastMapper: coverage differs on " << 100.0 * c.differs
            << "% of pixels; mean grey difference " << 100.0 * c.grey << "% over " << c.both << " pixels\n";
  return c.differs < 0.001 && c.grey < 0.06 && c.both > c.pixels / 10 ? 0 : 1;
}

/// Translucent nested iso-surfaces against VTK's GPU mapper, which composites the iso-surface
/// crossings it samples front to back with the scalar opacity function's value at each
/// iso-value: two concentric spheres of a signed distance field (64^3 on [-1,1]^3), the inner
/// (radius 0.4) opaque red, the outer (radius 0.6) green at opacity 0.4. The inner sphere must
/// show through: at the centre red makes 0.6 of the diffuse colour and green 0.4. Both are
/// shaded alike and the white specular adds to every channel (blue has nothing else), so the
/// red share (r - b) / ((r - b) + (g - b)) must be 0.6 +- 0.03, for us and for the GPU mapper
/// (measured: 0.598 and 0.602). The GPU mapper must cover the same pixels (bound 0.5%:
/// silhouettes; measured 0.03%) with a mean colour difference below 6% (measured 2.7%).
int translucentAgainstGpuMapper()
{
  vtkNew<vtkImageData> image;
  const int n = 64;
  image->SetDimensions(n, n, n);
  image->SetOrigin(-1.0, -1.0, -1.0);
  image->SetSpacing(2.0 / (n - 1), 2.0 / (n - 1), 2.0 / (n - 1));
  image->AllocateScalars(VTK_FLOAT, 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        double p[3];
        image->GetPoint(image->ComputePointId(std::array<int, 3>{ i, j, k }.data()), p);
        *static_cast<float*>(image->GetScalarPointer(i, j, k)) = float(vtkMath::Norm(p) - 0.6);
      }
  Scene scene;
  scene.mapper->SetInputData(image);
  vtkSmartPointer<vtkVolume> volume =
    isoVolume(scene.mapper, { { -0.2, { 1.0, 0.0, 0.0 } }, { 0.0, { 0.0, 1.0, 0.0 } } });
  vtkNew<vtkPiecewiseFunction> opacity; // 1 at the inner value, 0.4 at the outer one
  opacity->AddPoint(-0.2, 1.0);
  opacity->AddPoint(-0.1, 1.0);
  opacity->AddPoint(-0.05, 0.4);
  opacity->AddPoint(0.1, 0.4);
  volume->GetProperty()->SetScalarOpacity(opacity);
  scene.renderer->SetBackground(0.0, 0.0, 0.0);
  scene.renderer->AddVolume(volume);
  frame(scene.renderer, 20.0, 30.0);
  scene.window->Render();
  const std::vector<unsigned char> ours = grab(scene.window);
  const std::vector<unsigned char> theirs = renderWithGpuMapper(scene, volume, image);
  const Coverage c = compareCoverage(ours, theirs);
  const std::size_t centre = 3 * (150 * 300 + 150);
  auto redShare = [&](const std::vector<unsigned char>& rgb)
  {
    const double red = double(rgb[centre]) - rgb[centre + 2], green = double(rgb[centre + 1]) - rgb[centre + 2];
    return red / std::max(1.0, red + green);
  };
  std::cout << "translucent spheres: centre pixel ours " << int(ours[centre]) << "," << int(ours[centre + 1]) << ","
            << int(ours[centre + 2]) << " (red share " << redShare(ours) << "), GPU mapper " << int(theirs[centre])
            << "," << int(theirs[centre + 1]) << "," << int(theirs[centre + 2]) << " (red share " << redShare(theirs)
            << "); coverage differs on " << 100.0 * c.differs << "% of pixels; mean grey difference " << 100.0 * c.grey
            << "% over " << c.both << " pixels\n";
  return std::abs(redShare(ours) - 0.6) < 0.03 && std::abs(redShare(theirs) - 0.6) < 0.03 && c.differs < 0.005 &&
      c.grey < 0.06 && c.both > c.pixels / 20
    ? 0
    : 1;
}

/// An image with a direction matrix (VTK >= 9: point = origin + direction * spacing * index)
/// against the same image with the identity direction placed by the equivalent volume matrix
/// (origin, rotate, back): the mapper must draw the same picture (measured: identical but for
/// a few pixels of rounding; bound 0.05% of the channel values differing by more than 2
/// levels), and cover the pixels VTK's GPU mapper covers on the oriented image (bound 0.1%,
/// as in gpu_side_by_side; and 6% mean grey difference on the placed one). The GPU mapper's
/// shading of the oriented image differs from its own of the placed one (measured: 14% mean
/// grey difference, printed): it does not turn its gradients by the direction matrix, so the
/// grey levels are compared on the placed image only. Ignoring the direction fails all.
int directionMatrix(const std::string& data)
{
  vtkSmartPointer<vtkImageData> plain = read(data + "/engine.vti");
  plain->SetOrigin(10.0, -5.0, 3.0);
  vtkNew<vtkMatrix4x4> rotation; // 35 degrees about z, then 20 about x
  {
    vtkNew<vtkTransform> t;
    t->RotateX(20.0);
    t->RotateZ(35.0);
    rotation->DeepCopy(t->GetMatrix());
  }
  vtkNew<vtkImageData> oriented;
  oriented->ShallowCopy(plain);
  double direction[9];
  for (int row = 0; row < 3; ++row)
  {
    for (int column = 0; column < 3; ++column)
    {
      direction[3 * row + column] = rotation->GetElement(row, column);
    }
  }
  oriented->SetDirectionMatrix(direction);

  Scene scene;
  scene.renderer->SetBackground(0.0, 0.0, 0.0);
  // The reference: identity direction, the volume matrix rotating about the origin.
  scene.mapper->SetInputData(plain);
  vtkSmartPointer<vtkVolume> volume = isoVolume(scene.mapper, { { 120.0, Bone } });
  vtkNew<vtkTransform> placement;
  placement->Translate(plain->GetOrigin());
  placement->Concatenate(rotation);
  placement->Translate(-10.0, 5.0, -3.0);
  volume->SetUserTransform(placement);
  scene.renderer->AddVolume(volume);
  frame(scene.renderer);
  scene.window->Render();
  const std::vector<unsigned char> placed = grab(scene.window);
  const std::vector<unsigned char> gpuPlaced = renderWithGpuMapper(scene, volume, plain);
  double placedBounds[6];
  volume->GetBounds(placedBounds);
  // The image with the direction matrix, same camera.
  volume->SetUserTransform(nullptr);
  scene.mapper->SetInputData(oriented);
  scene.window->Render();
  const std::vector<unsigned char> ours = grab(scene.window);
  double orientedBounds[6];
  volume->GetBounds(orientedBounds);
  std::size_t strong = 0;
  for (std::size_t n = 0; n < ours.size(); ++n)
  {
    strong += std::abs(int(ours[n]) - int(placed[n])) > 2 ? 1 : 0;
  }
  const Coverage same = compareCoverage(ours, placed);
  const std::vector<unsigned char> gpuOriented = renderWithGpuMapper(scene, volume, oriented);
  const Coverage gpu = compareCoverage(ours, gpuOriented);
  const Coverage gpuOfPlaced = compareCoverage(placed, gpuPlaced);
  const Coverage gpuItself = compareCoverage(gpuOriented, gpuPlaced);
  double boundsError = 0.0;
  for (int n = 0; n < 6; ++n)
  {
    boundsError = std::max(boundsError, std::abs(placedBounds[n] - orientedBounds[n]));
  }
  std::cout << "direction matrix vs volume matrix: " << strong << " channel values differ by more than 2, "
            << 100.0 * same.differs << "% coverage differs; bounds differ by " << boundsError
            << "\nGPU mapper vs vtkIsoRayCastMapper: coverage differs on " << 100.0 * gpu.differs
            << "% of pixels with the direction matrix, " << 100.0 * gpuOfPlaced.differs
            << "% with the volume matrix; mean grey difference " << 100.0 * gpuOfPlaced.grey
            << "% with the volume matrix\nGPU mapper, direction matrix vs volume matrix: coverage differs on "
            << 100.0 * gpuItself.differs << "%, mean grey difference " << 100.0 * gpuItself.grey << "%\n";
  return strong <= ours.size() / 2000 && same.both > same.pixels / 20 && boundsError < 1e-6 && gpu.differs < 0.001 &&
      gpuOfPlaced.differs < 0.001 && gpuOfPlaced.grey < 0.06
    ? 0
    : 1;
}
/// The tie rule against VTK's own contouring, on 4x4x4 volumes with a boundary face or an
/// interior plateau slice exactly at the iso-value and values below or above it behind.
/// vtkFlyingEdges3D counts a vertex equal to the iso-value as inside: it emits triangles on the
/// slice where values below the iso-value lie behind it, and none where values above do. The
/// mapper must cover the same pixels (bound 1.5% of the covered ones, for silhouette pixels;
/// measured: 0-2 pixels of 14,000-25,000, and 0 where neither shows anything).
int tieRuleCoverage()
{
  bool ok = true;
  std::size_t coveredInAll = 0;
  for (const auto& [plateau, behind] : { std::pair{ 0, 150 }, { 0, 20 }, { 2, 150 }, { 2, 20 } })
  {
    vtkNew<vtkImageData> image;
    image->SetDimensions(4, 4, 4);
    image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i)
          *static_cast<unsigned char*>(image->GetScalarPointer(i, j, k)) =
            static_cast<unsigned char>(k == plateau ? 100 : (k < plateau ? 50 + 10 * k : behind + k));
    for (const double elevation : { 30.0, -120.0 })
    {
      Scene scene;
      scene.renderer->SetBackground(0.0, 0.0, 0.0);
      scene.mapper->SetInputData(image);
      vtkSmartPointer<vtkVolume> volume = isoVolume(scene.mapper, { { 100.0, Bone } });
      scene.renderer->AddVolume(volume);
      frame(scene.renderer, elevation, 20.0);
      scene.window->Render();
      const std::vector<unsigned char> ours = grab(scene.window);
      vtkNew<vtkFlyingEdges3D> edges;
      edges->SetInputData(image);
      edges->SetValue(0, 100.0);
      edges->Update();
      vtkNew<vtkPolyDataMapper> meshMapper;
      meshMapper->SetInputConnection(edges->GetOutputPort());
      meshMapper->ScalarVisibilityOff();
      vtkNew<vtkActor> mesh;
      mesh->SetMapper(meshMapper);
      // Unlit: coverage only (a zero-thickness plateau gives the mesh two coincident layers whose
      // gradient normals vanish, drawn black where lit).
      mesh->GetProperty()->LightingOff();
      scene.renderer->RemoveVolume(volume);
      scene.renderer->AddActor(mesh);
      scene.window->Render(); // the same camera
      const std::vector<unsigned char> theirs = grab(scene.window);
      std::size_t covered = 0, differs = 0;
      for (std::size_t p = 0; p < ours.size() / 3; ++p)
      {
        const bool a = ours[3 * p] + ours[3 * p + 1] + ours[3 * p + 2] > 0;
        const bool b = theirs[3 * p] + theirs[3 * p + 1] + theirs[3 * p + 2] > 0;
        covered += b;
        differs += a != b;
      }
      std::cout << "plateau slice " << plateau << " with " << behind << "+ behind, elevation " << elevation
                << ": flying edges " << edges->GetOutput()->GetNumberOfPolys() << " triangles, " << covered
                << " pixels; coverage differs on " << differs << "\n";
      ok = ok && differs <= covered * 15 / 1000;
      coveredInAll += covered;
    }
  }
  return ok && coveredInAll > 40000 ? 0 : 1;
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
      std::cout << name << ", " << isokd::nameOf(core[m]) << ": mapper " << c.hits << " hits, " << c.calls
                << " intersect calls; Core " << c.coreHits << ", " << c.coreCalls << "; depth on " << c.depthPixels
                << " pixels, largest difference " << c.depthError << (same ? "" : "  DIFFERENT") << "\n";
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
} // namespace isokd::testing
