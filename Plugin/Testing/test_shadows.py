"""Shadows and ambient occlusion in ParaView: the IsoKDShadows, IsoKDAmbientOcclusionSamples and
IsoKDAmbientOcclusionRadius properties of the "IsoKD Ray Cast" representation on a ball over a
floor (one distance field, generated here) under a scene light from above. Shadows and
occlusion only darken, and darken the floor where the ball hides the light and the sky.

    pvpython|pvbatch test_shadows.py <IsoKD.so> <out prefix> [<engine.vti> -V baseline.png -T dir]

With the engine, also its iso 120 with shadows and 8 ambient-occlusion rays against a baseline.
"""
import sys

from paraview.simple import (AddLight, CreateView, GetColorTransferFunction, GetOpacityTransferFunction,  # noqa: E402
                             Hide, LoadPlugin, ProgrammableSource, Render, SaveScreenshot, Show,
                             XMLImageDataReader)
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

plugin, prefix = sys.argv[1], sys.argv[2]
LoadPlugin(plugin, remote=False, ns=globals())

floor_scene = ProgrammableSource()
floor_scene.OutputDataSetType = "vtkImageData"
floor_scene.ScriptRequestInformation = """
executive = self.GetExecutive()
executive.GetOutputInformation(0).Set(executive.WHOLE_EXTENT(), 0, 40, 0, 40, 0, 40)
"""
floor_scene.Script = """
import numpy
out = self.GetImageDataOutput()
out.SetExtent(0, 40, 0, 40, 0, 40)
out.SetOrigin(-1.0, -1.0, -1.0)
out.SetSpacing(0.05, 0.05, 0.05)
k, j, i = numpy.mgrid[0:41, 0:41, 0:41]
x, y, z = -1.0 + 0.05 * i, -1.0 + 0.05 * j, -1.0 + 0.05 * k
ball = numpy.sqrt(x * x + y * y + (z + 0.2) ** 2) - 0.3
from vtkmodules.util.numpy_support import numpy_to_vtk
array = numpy_to_vtk(numpy.minimum(ball, z + 0.62).ravel(), deep=1)
array.SetName("distance")
out.GetPointData().SetScalars(array)
"""

view = CreateView("RenderView")
view.ViewSize = [240, 240]
view.OrientationAxesVisibility = 0
view.Background = [1.0, 1.0, 1.0]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.UseLight = 0  # no light kit: one scene light from above
light = AddLight(view=view)
light.Coords = "Scene"
light.Position = [0.3, 0.2, 5.0]
light.FocalPoint = [0.0, 0.0, 0.0]

surface = Show(floor_scene, view)
surface.SetRepresentationType("IsoKD Ray Cast")
surface.ColorArrayName = ["POINTS", "distance"]
colors = GetColorTransferFunction("distance")
colors.RGBPoints = [-1.0, 0.45, 0.45, 0.45, 2.0, 0.45, 0.45, 0.45]
opacity = GetOpacityTransferFunction("distance")
opacity.Points = [-1.0, 1.0, 0.5, 0.0, 2.0, 1.0, 0.5, 0.0]
surface.LookupTable = colors
surface.ScalarOpacityFunction = opacity
surface.IsosurfaceValues = [0.0]
surface.Shade = 1
camera = view.GetActiveCamera()
camera.SetPosition(2.0, -2.0, 3.0)
camera.SetFocalPoint(0.0, 0.0, -0.4)
camera.SetViewUp(0.0, 0.0, 1.0)


def picture(name):
    Render(view)
    png = "%s_%s.png" % (prefix, name)
    SaveScreenshot(png, view, ImageResolution=[240, 240])
    reader = vtkPNGReader()
    reader.SetFileName(png)
    reader.Update()
    image = reader.GetOutput()
    return vtk_to_numpy(image.GetPointData().GetScalars()).astype(int)[:, :3]


def occlusion_rays():
    active = surface.GetClientSideObject().GetActiveRepresentation()
    line = [t for t in str(active).splitlines() if "LastOcclusionRays:" in t]
    return int(line[0].split(":")[1]) if line else -1


plain = picture("plain")
failures = []
if occlusion_rays() != 0:
    failures.append("occlusion rays traced with shadows and AO off")
surface.IsoKDShadows = 1
shadowed = picture("shadows")
if occlusion_rays() <= 1000:
    failures.append("IsoKDShadows did not reach the mapper (%d occlusion rays)" % occlusion_rays())
if not (shadowed <= plain).all() or int((shadowed < plain).any(axis=1).sum()) < 200:
    failures.append("shadows must darken only, and the floor under the ball")
surface.IsoKDShadows = 0
surface.IsoKDAmbientOcclusionSamples = 8
surface.IsoKDAmbientOcclusionRadius = 0.3
occluded = picture("ao")
if occlusion_rays() <= 1000:
    failures.append("IsoKDAmbientOcclusionSamples did not reach the mapper")
if not (occluded <= plain).all() or int((occluded < plain).any(axis=1).sum()) < 200:
    failures.append("ambient occlusion must darken only, and where the ball meets the floor")
if len(sys.argv) > 3 and "-V" in sys.argv:
    # The engine with shadows and ambient occlusion, against its baseline.
    Hide(floor_scene, view)
    engine = XMLImageDataReader(FileName=[sys.argv[3]])
    display = Show(engine, view)
    display.SetRepresentationType("IsoKD Ray Cast")
    array = "density"
    display.ColorArrayName = ["POINTS", array]
    engine_colors = GetColorTransferFunction(array)
    engine_colors.RGBPoints = [0.0, 0.9, 0.85, 0.75, 255.0, 0.9, 0.85, 0.75]
    engine_opacity = GetOpacityTransferFunction(array)
    engine_opacity.Points = [0.0, 1.0, 0.5, 0.0, 255.0, 1.0, 0.5, 0.0]
    display.LookupTable = engine_colors
    display.ScalarOpacityFunction = engine_opacity
    display.IsosurfaceValues = [120.0]
    display.Shade = 1
    display.IsoKDShadows = 1
    display.IsoKDAmbientOcclusionSamples = 8
    view.Background = [0.1, 0.1, 0.15]
    light.Position = [128.0 + 150.0, 128.0 + 250.0, 64.0 + 500.0]
    light.FocalPoint = [128.0, 128.0, 64.0]
    view.ResetCamera()
    camera.Elevation(30)
    camera.Azimuth(30)
    camera.OrthogonalizeViewUp()
    Render(view)
    png = prefix + "_engine.png"
    SaveScreenshot(png, view, ImageResolution=[240, 240])
    from vtkmodules.vtkTestingRendering import vtkTesting
    testing = vtkTesting()
    for argument in sys.argv[sys.argv.index("-V"):sys.argv.index("-V") + 4]:
        testing.AddArgument(argument)
    if testing.RegressionTest(png, 0.05) != vtkTesting.PASSED:
        failures.append("the engine with shadows and AO differs from its baseline")
if failures:
    sys.exit("; ".join(failures))
print("shadows and ambient occlusion: %d and %d pixels darker" % (int((shadowed < plain).any(axis=1).sum()),
                                                                    int((occluded < plain).any(axis=1).sum())))
