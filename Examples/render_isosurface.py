"""A full VTK pipeline with IsoKD: reader -> vtkIsoKdTreeFilter -> vtkIsoRayCastMapper ->
offscreen render -> PNG. Run with pvpython (or pvbatch) after building IsoKD:

    pvpython Examples/render_isosurface.py build/lib/python3/dist-packages Data/marschner_lobb.vti 0.5 out.png

Under ctest it also compares the picture with a baseline (vtkTesting): add -V baseline.png.
"""
import sys

sys.path.insert(0, sys.argv[1])
from isokd import vtkIsoKdTreeFilter, vtkIsoRayCastMapper  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLImageDataReader  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGWriter  # noqa: E402
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,  # noqa: E402
                                         vtkVolume, vtkVolumeProperty, vtkWindowToImageFilter)
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401  (the OpenGL render window)

data, iso, png = sys.argv[2], float(sys.argv[3]), sys.argv[4]

reader = vtkXMLImageDataReader()
reader.SetFileName(data)
tree = vtkIsoKdTreeFilter()              # builds the min/max kD-tree once, attaches it to the image
tree.SetInputConnection(reader.GetOutputPort())
mapper = vtkIsoRayCastMapper()           # uses the attached tree for any iso-value
mapper.SetInputConnection(tree.GetOutputPort())

prop = vtkVolumeProperty()
prop.GetIsoSurfaceValues().SetValue(0, iso)
colors = vtkColorTransferFunction()
colors.AddRGBPoint(iso, 0.95, 0.85, 0.7)
prop.SetColor(colors)
prop.ShadeOn()
volume = vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)

renderer = vtkRenderer()
renderer.AddVolume(volume)
renderer.SetBackground(0.1, 0.1, 0.15)
window = vtkRenderWindow()
window.SetOffScreenRendering(1)
window.SetSize(400, 400)
window.AddRenderer(renderer)
renderer.ResetCamera()
renderer.GetActiveCamera().Elevation(30)
renderer.GetActiveCamera().Azimuth(30)
renderer.GetActiveCamera().OrthogonalizeViewUp()
window.Render()

grab = vtkWindowToImageFilter()
grab.SetInput(window)
writer = vtkPNGWriter()
writer.SetFileName(png)
writer.SetInputConnection(grab.GetOutputPort())
writer.Write()
print("%s: %d rays, %d hits, %.1f ms, attached tree used: %s" % (
    png, mapper.GetLastRays(), mapper.GetLastHits(), 1e3 * mapper.GetLastRenderSeconds(),
    bool(mapper.GetLastUsedAttachedTree())))

if "-V" in sys.argv:
    from vtkmodules.vtkTestingRendering import vtkTesting
    testing = vtkTesting()
    for argument in sys.argv[sys.argv.index("-V"):]:
        testing.AddArgument(argument)
    testing.SetRenderWindow(window)
    if not mapper.GetLastUsedAttachedTree():
        sys.exit("the mapper did not use the tree of vtkIsoKdTreeFilter")
    sys.exit(0 if testing.RegressionTest(0.05) == vtkTesting.PASSED else 1)
