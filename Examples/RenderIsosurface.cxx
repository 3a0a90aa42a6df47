// The pipeline of render_isosurface.py in C++: reader -> vtkIsoKdTreeFilter ->
// vtkIsoRayCastMapper -> offscreen render window -> PNG. It renders wherever VTK can open a
// window: under X (Xvfb) with ParaView's VTK, and with no display at all on a VTK built for
// OSMesa (scripts/osmesa.sh).
//
//   isokd-vtk-render volume.vti iso out.png [-V baseline.png -T dir]
//
// With -V it also compares the picture with a baseline (vtkTesting, threshold 0.05) and exits
// non-zero when they differ or when the mapper did not use the filter's tree.
#include "vtkIsoKdTreeFilter.h"
#include "vtkIsoRayCastMapper.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkContourValues.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTesting.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLImageDataReader.h>

#include <cstdlib>
#include <iostream>
#include <string>

int main(int argc, char* argv[])
{
  if (argc < 4)
  {
    std::cerr << "usage: isokd-vtk-render volume.vti iso out.png [-V baseline.png -T dir]\n";
    return 1;
  }
  const double iso = std::atof(argv[2]);
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(argv[1]);
  vtkNew<vtkIsoKdTreeFilter> tree; // builds the min/max kD-tree once, attaches it to the image
  tree->SetInputConnection(reader->GetOutputPort());
  vtkNew<vtkIsoRayCastMapper> mapper; // uses the attached tree for any iso-value
  mapper->SetInputConnection(tree->GetOutputPort());

  vtkNew<vtkVolumeProperty> property;
  property->GetIsoSurfaceValues()->SetValue(0, iso);
  vtkNew<vtkColorTransferFunction> colors;
  colors->AddRGBPoint(iso, 0.95, 0.85, 0.7);
  property->SetColor(colors);
  property->ShadeOn();
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(0.1, 0.1, 0.15);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(400, 400);
  window->AddRenderer(renderer);
  renderer->ResetCamera();
  renderer->GetActiveCamera()->Elevation(30);
  renderer->GetActiveCamera()->Azimuth(30);
  renderer->GetActiveCamera()->OrthogonalizeViewUp();
  window->Render();
  if (mapper->GetLastRays() == 0)
  {
    std::cerr << "isokd-vtk-render: nothing was rendered (see the errors above)\n";
    return 1;
  }

  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(argv[3]);
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  std::cout << argv[3] << ": " << mapper->GetLastRays() << " rays, " << mapper->GetLastHits() << " hits, "
            << 1e3 * mapper->GetLastRenderSeconds() << " ms, window " << window->GetClassName()
            << ", attached tree used: " << (mapper->GetLastUsedAttachedTree() ? "yes" : "no") << "\n";

  vtkNew<vtkTesting> testing;
  bool compare = false;
  for (int n = 4; n < argc; ++n)
  {
    testing->AddArgument(argv[n]);
    compare = compare || std::string(argv[n]) == "-V";
  }
  if (!compare)
  {
    return 0;
  }
  if (!mapper->GetLastUsedAttachedTree())
  {
    std::cerr << "the mapper did not use the tree of vtkIsoKdTreeFilter\n";
    return 1;
  }
  testing->SetRenderWindow(window);
  return testing->RegressionTest(0.05) == vtkTesting::PASSED ? 0 : 1;
}
