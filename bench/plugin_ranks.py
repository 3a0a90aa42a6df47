"""Render time of the IsoKD Ray Cast representation in pvbatch, for 1 and 2 MPI ranks:

    pvbatch plugin_ranks.py <IsoKD.so> <engine.vti> [threads]
    mpirun --allow-run-as-root --oversubscribe -np 2 pvbatch --mpi plugin_ranks.py <IsoKD.so> <engine.vti>

Prints the time to build the kD-trees (the "IsoKD kD-Tree" filter: each rank builds the tree of
its own piece; timed until every rank's output is gathered, so the slowest rank counts), the
first frame (the representation uses the attached trees) and the median of 5 later frames
(tracing + compositing), engine iso 120 (opaque) at 1024x1024: in the view as ParaView makes it
(5.11 turns FXAA on: a full-window pass on rank 0, on llvmpipe dearer than the trace itself and
the same for any representation), and again with FXAA off.
"""
import sys
import time

from paraview.simple import CreateView, GetOpacityTransferFunction, LoadPlugin, Render, Show, XMLImageDataReader

LoadPlugin(sys.argv[1], remote=False, ns=globals())
from paraview import servermanager  # noqa: E402

ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
# The machine's 2 cores shared among the ranks, unless given (e.g. 1 for 1 rank x 1 thread).
threads = int(sys.argv[3]) if len(sys.argv) > 3 else max(1, 2 // ranks)
reader = XMLImageDataReader(FileName=[sys.argv[2]])
reader.UpdatePipeline()
reader.GetDataInformation().GetNumberOfPoints()  # gathers from every rank: all have read
tree = IsoKDkDTree(Input=reader, Threads=threads)  # noqa: F821  (defined by LoadPlugin)
start = time.time()
tree.UpdatePipeline()
tree.GetDataInformation().GetNumberOfPoints()
build = time.time() - start
view = CreateView("RenderView")
view.ViewSize = [1024, 1024]
shown = Show(tree, view)
shown.SetRepresentationType("IsoKD Ray Cast")
shown.ColorArrayName = ["POINTS", "density"]
shown.IsosurfaceValues = [120.0]
# Opaque, as in the other benchmarks (switching the representation colours by density, whose
# default opacity map would make the surface translucent).
GetOpacityTransferFunction("density").Points = [0.0, 1.0, 0.5, 0.0, 255.0, 1.0, 0.5, 0.0]
shown.Shade = 1
shown.IsoKDThreads = threads
view.ResetCamera()
camera = view.GetActiveCamera()
camera.Elevation(30)
camera.Azimuth(30)
camera.OrthogonalizeViewUp()
start = time.time()
Render(view)
first = time.time() - start


def median_frame():
    """The median of 5 frames, each after a small turn of the camera (traced again)."""
    frames = []
    for n in range(5):
        camera.Azimuth(0.5)
        start = time.time()
        Render(view)
        frames.append(time.time() - start)
    return sorted(frames)[2]


def rank0_trace():
    """Rank 0's own trace of the last frame (its mapper's time inside the frame)."""
    active = shown.GetClientSideObject().GetActiveRepresentation()
    trace = [line.split(":")[1] for line in str(active).splitlines() if "LastTraceSeconds" in line]
    return trace[0].strip() if trace else "?"


fxaa = view.UseFXAA
frame, trace = median_frame(), rank0_trace()
view.UseFXAA = 0
plain_frame, plain_trace = median_frame(), rank0_trace()
print("ranks %d x %d threads: tree build %.3f s, first frame %.3f s, median frame %.3f s (FXAA %s), "
      "rank 0 trace %s s; FXAA off: median frame %.3f s, rank 0 trace %s s"
      % (ranks, threads, build, first, frame, "on" if fxaa else "off", trace, plain_frame, plain_trace))
