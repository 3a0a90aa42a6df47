"""Render time of the IsoKD Ray Cast representation in pvbatch, for 1 and 2 MPI ranks:

    pvbatch plugin_ranks.py <IsoKD.so> <engine.vti>
    mpirun --allow-run-as-root --oversubscribe -np 2 pvbatch --mpi plugin_ranks.py <IsoKD.so> <engine.vti>

Prints the first frame (reading, each rank's kD-tree build for its piece, tracing) and the
median of 5 later frames (tracing + compositing), engine iso 120 at 1024x1024.
"""
import sys
import time

from paraview.simple import CreateView, LoadPlugin, Render, Show, XMLImageDataReader

LoadPlugin(sys.argv[1], remote=False, ns=globals())
reader = XMLImageDataReader(FileName=[sys.argv[2]])
view = CreateView("RenderView")
view.ViewSize = [1024, 1024]
shown = Show(reader, view)
shown.SetRepresentationType("IsoKD Ray Cast")
shown.ColorArrayName = ["POINTS", "density"]
shown.IsosurfaceValues = [120.0]
shown.Shade = 1
from paraview import servermanager  # noqa: E402

ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
shown.IsoKDThreads = max(1, 2 // ranks)  # the machine's 2 cores shared among the ranks
view.ResetCamera()
camera = view.GetActiveCamera()
camera.Elevation(30)
camera.Azimuth(30)
camera.OrthogonalizeViewUp()
start = time.time()
Render(view)
first = time.time() - start
frames = []
for n in range(5):
    camera.Azimuth(0.5)
    start = time.time()
    Render(view)
    frames.append(time.time() - start)
frames.sort()
print("ranks %d x %d threads: first frame %.3f s, median frame %.3f s" % (ranks, max(1, 2 // ranks), first, frames[2]))
