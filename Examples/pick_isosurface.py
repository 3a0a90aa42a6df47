"""Pointing at an iso-surface: a click places a marker on the exact surface point under the mouse
(vtkIsoPicker as the interactor's picker), and the picked point, normal, iso-surface and cell
are printed. Run with pvpython after building IsoKD:

    pvpython Examples/pick_isosurface.py build/lib/python3/dist-packages Data/sphere.vti 0

(left click: pick; the usual trackball camera otherwise). --test: no window on the screen; one
click at the window's centre, driven through the interactor (SetEventPosition + InvokeEvent),
and the marker must end on the surface (for the project's sphere of radius 0.6: at 0.6 from its
centre).
"""
import math
import sys

sys.path.insert(0, sys.argv[1])
from isokd import vtkIsoKdTreeFilter, vtkIsoPicker, vtkIsoRayCastMapper  # noqa: E402
from vtkmodules.vtkFiltersSources import vtkSphereSource  # noqa: E402
from vtkmodules.vtkInteractionStyle import vtkInteractorStyleTrackballCamera  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLImageDataReader  # noqa: E402
from vtkmodules.vtkRenderingCore import (vtkActor, vtkColorTransferFunction, vtkPolyDataMapper,  # noqa: E402
                                         vtkRenderer, vtkRenderWindow, vtkRenderWindowInteractor, vtkVolume,
                                         vtkVolumeProperty)
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401  (the OpenGL render window)

data, iso, testing = sys.argv[2], float(sys.argv[3]), "--test" in sys.argv

reader = vtkXMLImageDataReader()
reader.SetFileName(data)
tree = vtkIsoKdTreeFilter()
tree.SetInputConnection(reader.GetOutputPort())
mapper = vtkIsoRayCastMapper()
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

# The marker: a small red ball, itself not pickable (picks go through it to the surface).
ball = vtkSphereSource()
ball.SetThetaResolution(24)
ball.SetPhiResolution(24)
marker = vtkActor()
marker.SetMapper(vtkPolyDataMapper())
marker.GetMapper().SetInputConnection(ball.GetOutputPort())
marker.GetProperty().SetColor(1.0, 0.2, 0.1)
marker.PickableOff()
marker.VisibilityOff()

renderer = vtkRenderer()
renderer.AddVolume(volume)
renderer.AddActor(marker)
renderer.SetBackground(0.1, 0.1, 0.15)
window = vtkRenderWindow()
window.SetSize(500, 500)
window.SetMultiSamples(0)
window.AddRenderer(renderer)
window.SetOffScreenRendering(1 if testing else 0)
interactor = vtkRenderWindowInteractor()
interactor.SetRenderWindow(window)
interactor.SetInteractorStyle(vtkInteractorStyleTrackballCamera())
picker = vtkIsoPicker()
interactor.SetPicker(picker)
renderer.ResetCamera()
renderer.GetActiveCamera().Elevation(30)
renderer.GetActiveCamera().Azimuth(30)
renderer.GetActiveCamera().OrthogonalizeViewUp()
window.Render()
bounds = volume.GetBounds()
ball.SetRadius(0.015 * math.dist(bounds[0::2], bounds[1::2]))


def on_picked(picker, event):
    """EndPickEvent: move the marker onto the picked point (or hide it after a miss)."""
    if picker.GetVolume() is None:
        marker.VisibilityOff()
        print("miss")
        return
    marker.SetPosition(picker.GetPickPosition())
    marker.VisibilityOn()
    print("iso-surface %d at (%.6f, %.6f, %.6f), normal (%.4f, %.4f, %.4f), cell %s" % (
        (picker.GetIsoSurfaceIndex(),) + picker.GetPickPosition() + picker.GetPickNormal() +
        (picker.GetCellIJK(),)))


def on_click(interactor, event):
    x, y = interactor.GetEventPosition()
    interactor.GetPicker().Pick(x, y, 0.0, renderer)
    window.Render()


picker.AddObserver("EndPickEvent", on_picked)
interactor.AddObserver("LeftButtonPressEvent", on_click, 1.0)  # before the camera style's rotation

if not testing:
    interactor.Initialize()
    interactor.Start()
    sys.exit(0)

interactor.Initialize()
width, height = window.GetSize()
interactor.SetEventPosition(width // 2, height // 2)
interactor.InvokeEvent("LeftButtonPressEvent")
interactor.InvokeEvent("LeftButtonReleaseEvent")
centre = [0.5 * (bounds[2 * a] + bounds[2 * a + 1]) for a in range(3)]
placed = marker.GetPosition()
print("marker at %.6f from the volume's centre" % math.dist(placed, centre))
if not marker.GetVisibility() or abs(math.dist(placed, centre) - 0.6) > 4e-3:
    sys.exit("the marker did not land on the sphere's surface")
