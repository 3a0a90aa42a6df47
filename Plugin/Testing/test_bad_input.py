"""Bad input for the IsoKD plugin under two MPI ranks: an image with cell data only and an
image too small to give both ranks a piece. Each must draw nothing for what it cannot use,
report it, and leave ParaView running. (The filter's bad input is tested in C++.)

    mpirun -np 2 pvbatch --mpi test_bad_input.py <IsoKD.so>
"""
import sys

from paraview.simple import (CreateView, Delete, LoadPlugin, PointDatatoCellData, Render, Show,  # noqa: E402
                             Wavelet)

LoadPlugin(sys.argv[1], remote=False, ns=globals())
view = CreateView("RenderView")
view.ViewSize = [200, 200]

# Cell data only: the representation has no point array to ray-cast.
wavelet = Wavelet(WholeExtent=[0, 20, 0, 20, 0, 20])
cells = PointDatatoCellData(Input=wavelet)
cells.PassPointData = 0
shown = Show(cells, view)
shown.SetRepresentationType("IsoKD Ray Cast")
shown.ColorArrayName = ["CELLS", "RTData"]
shown.IsosurfaceValues = [150.0]
Render(view)

# One cell in x: a 2x2x2 image split over two ranks leaves one rank an empty piece.
tiny = Wavelet(WholeExtent=[0, 1, 0, 1, 0, 1])
small = Show(tiny, view)
small.SetRepresentationType("IsoKD Ray Cast")
small.ColorArrayName = ["POINTS", "RTData"]
small.IsosurfaceValues = [150.0]
Render(view)

Delete(view)
del view
print("bad input handled")
