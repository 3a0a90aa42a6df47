// Shared scaffolding of the vtkIsoRayCastMapper tests: an offscreen window with a renderer and
// the mapper, a volume of given iso-values and colours, the default view, pixel grabbing.
#pragma once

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

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <tuple>

namespace isokd::testing
{
inline vtkSmartPointer<vtkImageData> read(const std::string& path)
{
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}

/// A volume of `image` showing `isoValues` (one colour each) through `mapper`.
inline vtkSmartPointer<vtkVolume> isoVolume(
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

inline void frame(vtkRenderer* renderer, double elevation = 30.0, double azimuth = 30.0)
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

/// Adds an opaque ball of polygons (its own source and mapper: VTK 9.1 draws a polygon mapper
/// shared by two windows, two GL contexts, from the other context's buffers).
inline void addBall(
  vtkRenderer* renderer, const std::array<double, 3>& centre, double radius, const std::array<double, 3>& color)
{
  vtkNew<vtkSphereSource> ball;
  ball->SetCenter(centre[0], centre[1], centre[2]);
  ball->SetRadius(radius);
  ball->SetThetaResolution(48);
  ball->SetPhiResolution(48);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(ball->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(color[0], color[1], color[2]);
  renderer->AddActor(actor);
}

inline const std::array<double, 3> Bone{ 0.95, 0.9, 0.8 };

/// The window's pixels as RGB bytes.
inline std::vector<unsigned char> grab(vtkRenderWindow* window)
{
  vtkNew<vtkWindowToImageFilter> grabber;
  grabber->SetInput(window);
  grabber->SetInputBufferTypeToRGB();
  grabber->ReadFrontBufferOff();
  grabber->Update();
  auto* pixels = vtkUnsignedCharArray::SafeDownCast(grabber->GetOutput()->GetPointData()->GetScalars());
  return std::vector<unsigned char>(pixels->GetPointer(0), pixels->GetPointer(0) + pixels->GetNumberOfValues());
}

/// Comparisons with references (TestIsoRayCastMapperReferences.cxx); 0 when they pass.
int sideBySideWithGpuMapper(const std::string& data);
int directionMatrix(const std::string& data);
int translucentAgainstGpuMapper();
int sameAsCore(const std::string& projectData);
int tieRuleCoverage();
} // namespace isokd::testing
