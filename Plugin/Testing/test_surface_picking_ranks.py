"""ConvertDisplayToPointOnSurface over an IsoKD surface gives the same points on 1 and 2 MPI
ranks and from a client of pvserver: each rank's selection passes draw the ids of its own
piece, ParaView keeps the nearest rank's pixel and intersects the ray with that rank's cell, so
the point (and the snapped grid point) does not depend on how the volume is split or where it
is rendered. Over the background all are False.

    pvbatch test_surface_picking_ranks.py record <IsoKD.so> <sphere.vti> <out.json>
    mpiexec -np 2 pvbatch --mpi test_surface_picking_ranks.py record <IsoKD.so> <sphere.vti> <out.json>
    pvpython test_surface_picking_ranks.py record <IsoKD.so> <sphere.vti> <out.json> --server HOST:PORT
    pvpython test_surface_picking_ranks.py compare <one_rank.json> <two_ranks.json>
"""
import json
import math
import sys


def sphere_view(plugin, data):
    """The sphere of `data` (iso 0) as "IsoKD Ray Cast" in a 200x200 view, seen obliquely (the
    camera set after the first render, which resets it); from a client of pvserver with
    --server HOST:PORT. Returns the reader and the view."""
    from paraview.simple import Connect, CreateView, LoadPlugin, Render, Show, XMLImageDataReader
    if "--server" in sys.argv:
        host, port = sys.argv[sys.argv.index("--server") + 1].split(":")
        Connect(host, int(port))
        LoadPlugin(plugin, remote=True, ns=globals())
    LoadPlugin(plugin, remote=False, ns=globals())
    reader = XMLImageDataReader(FileName=[data])
    view = CreateView("RenderView")
    view.ViewSize = [200, 200]
    view.OrientationAxesVisibility = 0
    display = Show(reader, view)
    display.SetRepresentationType("IsoKD Ray Cast")
    display.IsosurfaceValues = [0.0]
    Render(view)
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraPosition = [2.0, -1.6, 1.4]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraViewAngle = 30.0
    Render(view)
    return reader, view


def record(plugin, data, out):
    _, view = sphere_view(plugin, data)
    points = {}
    for snap in (False, True):
        for y in range(4, 200, 12):
            for x in range(5, 200, 12):
                world, normal = [0.0] * 3, [0.0] * 3
                found = view.SMProxy.ConvertDisplayToPointOnSurface([x, y], world, normal, snap)
                points[f"{x},{y},{int(snap)}"] = world if found else None
    with open(out, "w") as f:
        json.dump(points, f)


def compare(one, two):
    with open(one) as f, open(two) as g:
        a, b = json.load(f), json.load(g)
    on_surface = sum(p is not None for p in a.values())
    differ = [k for k in a if (a[k] is None) != (b[k] is None) or (a[k] and math.dist(a[k], b[k]) > 1e-9)]
    print(f"{len(a)} queries, {on_surface} on the surface; {len(differ)} differ between the two runs")
    if differ or on_surface < 100 or len(a) - on_surface < 30:
        sys.exit("differ at " + ", ".join(f"{k}: {a[k]} / {b[k]}" for k in differ[:10]) if differ
                 else "the queries do not cover both the surface and the background")


if __name__ == "__main__":
    if sys.argv[1] == "record":
        record(*sys.argv[2:5])
    else:
        compare(*sys.argv[2:4])
