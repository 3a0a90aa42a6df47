"""1 and 2 MPI ranks draw the same translucent picture (ParaView's default opacity map makes
IsoKD's surfaces translucent): each rank composites its piece's crossings front to back, IceT
blends the ranks' premultiplied layers in visibility order, and "over" is associative, so the
pictures agree to 8-bit rounding (at most 2 levels). FXAA is off: ParaView applies it to the
image IceT composited from 2 ranks but not to a volume drawn by 1 rank, which moves edge pixels
by up to ~40 levels (FXAA's own effect, not the compositing's).

    pvbatch test_translucent_ranks.py render <IsoKD.so> <engine.vti> <out.png>
    mpiexec -np 2 pvbatch --mpi test_translucent_ranks.py render <IsoKD.so> <engine.vti> <out.png>
    pvpython test_translucent_ranks.py compare <one_rank.png> <two_ranks.png>
"""
import sys

import numpy


def render(plugin, data, png):
    from paraview.simple import CreateView, Delete, LoadPlugin, Render, SaveScreenshot, Show, XMLImageDataReader
    LoadPlugin(plugin, remote=False, ns=globals())
    view = CreateView("RenderView")
    view.ViewSize = [512, 512]
    view.OrientationAxesVisibility = 0
    view.UseFXAA = 0
    view.Background = [0.1, 0.1, 0.15]
    display = Show(XMLImageDataReader(FileName=[data]), view)
    display.SetRepresentationType("IsoKD Ray Cast")  # ParaView's default opacity ramp: translucent
    display.IsosurfaceValues = [60.0, 120.0]
    view.ResetCamera()
    camera = view.GetActiveCamera()
    camera.Elevation(30)
    camera.Azimuth(30)
    camera.OrthogonalizeViewUp()
    Render(view)
    SaveScreenshot(png, view, ImageResolution=[512, 512])
    Delete(view)


def read(path):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    width, height, _ = reader.GetOutput().GetDimensions()
    return vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars()).reshape(height, width, -1)[:, :, :3]


def compare(one, two):
    a, b = read(one).astype(int), read(two).astype(int)
    background = a[0, 0]
    surface = numpy.any(numpy.abs(a - background) > 8, axis=2).mean()
    difference = numpy.abs(a - b).max(axis=2)
    print("surface %.1f%% of the view; 2 ranks differ from 1 in %.2f%% of the pixels, at most %d levels"
          % (100 * surface, 100 * (difference > 0).mean(), difference.max()))
    if surface < 0.05 or difference.max() > 2:
        raise SystemExit("1 and 2 ranks disagree (or nothing was drawn)")


if sys.argv[1] == "render":
    render(*sys.argv[2:5])
else:
    compare(*sys.argv[2:4])
