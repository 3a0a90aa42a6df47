"""The VTK path, timed: reader -> vtkIsoKdTreeFilter -> vtkIsoRayCastMapper ->
offscreen render window, on the camera file of ../shared/bench/anchors_vtk.py. Run under
pvpython with a display (bench/engine_benchmark.py does, beside the anchors):

    pvpython vtk_path.py <IsoKD python dir> <volume.vti> <iso> <camera.json> <threads> <frames>

Prints one JSON object: the filter's build time and, for VTK's default window (4x multisampling)
and for one without multisampling (as ParaView's views are), the median window frame (trace +
colour/depth upload and quad + the window's own frame), the median of the mapper's own trace
time in the same frames (Core's ray caster inside the mapper), their ratio, the median frame of
the same window left empty, and the pixels hit.
"""
import json
import statistics
import sys
import time

sys.path.insert(0, sys.argv[1])
from isokd import vtkIsoKdTreeFilter, vtkIsoRayCastMapper  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLImageDataReader  # noqa: E402
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,  # noqa: E402
                                         vtkVolume, vtkVolumeProperty)
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401  (the OpenGL render window)

data, iso, camera_file, threads, frames = sys.argv[2], float(sys.argv[3]), sys.argv[4], int(sys.argv[5]), int(
    sys.argv[6])
with open(camera_file) as f:
    camera = json.load(f)

reader = vtkXMLImageDataReader()
reader.SetFileName(data)
reader.Update()
tree = vtkIsoKdTreeFilter()
tree.SetInputConnection(reader.GetOutputPort())
tree.SetNumberOfThreads(threads)
start = time.perf_counter()
tree.Update()
build = time.perf_counter() - start

mapper = vtkIsoRayCastMapper()
mapper.SetInputConnection(tree.GetOutputPort())
mapper.SetNumberOfThreads(threads)
prop = vtkVolumeProperty()  # the scene of anchors_vtk.py's GPU mapper: white, shaded
prop.GetIsoSurfaceValues().SetValue(0, iso)
colors = vtkColorTransferFunction()
colors.AddRGBPoint(iso, 1.0, 1.0, 1.0)
prop.SetColor(colors)
prop.ShadeOn()
volume = vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)
def timed_frames(window, view, count):
    times = []
    for _ in range(count):
        view.Modified()  # the same view again, traced again
        start = time.perf_counter()
        window.Render()
        times.append(time.perf_counter() - start)
    return times


def measure(multisamples):
    """Frames of the volume, the mapper's traces, then frames of the same window left empty."""
    renderer = vtkRenderer()
    renderer.AddVolume(volume)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    if multisamples is not None:
        window.SetMultiSamples(multisamples)
    window.SetSize(camera["W"], camera["W"])
    window.AddRenderer(renderer)
    view = renderer.GetActiveCamera()
    view.SetPosition(camera["position"])
    view.SetFocalPoint(camera["focal"])
    view.SetViewUp(camera["up"])
    view.SetViewAngle(camera["angle"])
    renderer.ResetCameraClippingRange()
    window.Render()  # first frame: GL set-up
    window_frames, traces = [], []
    for _ in range(frames):
        window_frames += timed_frames(window, view, 1)
        traces.append(mapper.GetLastRenderSeconds())
    if not mapper.GetLastUsedAttachedTree():
        sys.exit("vtk_path: the mapper did not use the filter's tree")
    hit = mapper.GetLastHits() / mapper.GetLastRays()
    renderer.RemoveVolume(volume)
    empty = timed_frames(window, view, frames)
    frame, trace = statistics.median(window_frames), statistics.median(traces)
    return {"multisamples": window.GetMultiSamples(), "frame": frame, "frame_min": min(window_frames),
            "trace": trace, "overhead": frame / trace - 1.0, "empty_window": statistics.median(empty), "hit": hit}


# VTK's default window (multisampled) and a window without multisampling, as ParaView's views use.
print(json.dumps({"build": build, "default": measure(None), "no_msaa": measure(0)}))
