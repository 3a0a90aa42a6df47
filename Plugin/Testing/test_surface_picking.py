"""ParaView's picking on an IsoKD surface (the project's sphere.vti, iso 0, radius 0.6): the
"IsoKD Ray Cast" representation takes part in hardware selection, so at every pixel of a grid

- cell and point selection (the rubber band, Hover Cells / Hover Points, and the first step of
  ConvertDisplayToPointOnSurface) report the cell that vtkIsoPicker's exact pick through
  display point (x, y) lies in, and the grid point nearest that pick (a corner of the cell,
  within half a cell on each axis);
- ConvertDisplayToPointOnSurface (the ruler's and the 3D widgets' snapping, Pick Center of
  Rotation) is True over the surface and False over the background. ParaView intersects the
  pixel's ray with the selected cell (vtkPVRayCastPickingHelper), so its point is where that
  ray enters the picked cell: on the cell, in front of the exact point and within one cell
  diagonal of it. With snapping it is the grid point the point selection named.

    pvpython|pvbatch test_surface_picking.py <IsoKD.so> <isokd python dir> <sphere.vti>
"""
import math
import sys

from paraview import servermanager
from test_surface_picking_ranks import sphere_view
from vtkmodules.vtkCommonCore import vtkCollection

plugin, python_dir, data = sys.argv[1:4]
reader, view = sphere_view(plugin, data)
sys.path.insert(0, python_dir)
from isokd import vtkIsoPicker  # noqa: E402

image = reader.GetClientSideObject().GetOutput()
dims, origin, spacing = image.GetDimensions(), image.GetOrigin(), image.GetSpacing()
diagonal = math.sqrt(sum(s * s for s in spacing))
renderer = view.GetRenderer()
picker = vtkIsoPicker()


def selected_ids(select, pixel):
    """The (process, id) pairs of a cell or point selection at one pixel; [] when nothing."""
    reps, sources = vtkCollection(), vtkCollection()
    select([pixel[0], pixel[1], pixel[0], pixel[1]], reps, sources, False)
    if sources.GetNumberOfItems() == 0:
        return []
    source = servermanager._getPyProxy(sources.GetItemAsObject(0))
    return list(source.IDs)


def index_of(point, axis):
    return (point[axis] - origin[axis]) / spacing[axis]


# Each kind of query in turn over the whole grid: ParaView keeps the selection buffers it
# captured until the camera or the field association changes.
grid = [(x, y) for y in range(4, 200, 8) for x in range(5, 200, 8)]
exact = {}
for x, y in grid:
    # The surface under display point (x, y): the ray through the pixel's lower-left corner
    # (VTK's DisplayToWorld of (x, y), ParaView's ray), where the pixel shows the surface.
    if picker.Pick(x, y, 0.0, renderer) and picker.Pick(x - 0.5, y - 0.5, 0.0, renderer):
        exact[(x, y)] = (picker.GetCellIJK(), picker.GetPickPosition())
cells = {pixel: selected_ids(view.SMProxy.SelectSurfaceCells, pixel) for pixel in grid}
on_surface = {}
for pixel in grid:
    world, normal = [0.0] * 3, [0.0] * 3
    on_surface[pixel] = (view.SMProxy.ConvertDisplayToPointOnSurface(list(pixel), world, normal, False), world)
points = {pixel: selected_ids(view.SMProxy.SelectSurfacePoints, pixel) for pixel in grid}
snapped = {}
for pixel in exact:
    world, normal = [0.0] * 3, [0.0] * 3
    view.SMProxy.ConvertDisplayToPointOnSurface(list(pixel), world, normal, True)
    snapped[pixel] = world

failures, worst = [], 0.0
for pixel in grid:
    if pixel not in exact:
        if cells[pixel] or on_surface[pixel][0]:
            failures.append(f"{pixel}: background, yet selected {cells[pixel]} / a point on the surface")
        continue
    (i, j, k), position = exact[pixel]
    if cells[pixel] != [0, i + (dims[0] - 1) * (j + (dims[1] - 1) * k)]:
        failures.append(f"{pixel}: cells {cells[pixel]}, the pick's cell is {(i, j, k)}")
    if len(points[pixel]) != 2:
        failures.append(f"{pixel}: points {points[pixel]}")
        continue
    id = points[pixel][1]
    corner = (id % dims[0], id // dims[0] % dims[1], id // (dims[0] * dims[1]))
    for axis, low in enumerate((i, j, k)):
        if corner[axis] not in (low, low + 1) or abs(index_of(position, axis) - corner[axis]) > 0.5 + 1e-9:
            failures.append(f"{pixel}: point {corner} is not the grid point nearest {position}")
    grid_point = [origin[a] + corner[a] * spacing[a] for a in range(3)]
    if math.dist(snapped[pixel], grid_point) > 1e-6:
        failures.append(f"{pixel}: snapped to {snapped[pixel]}, not the grid point {grid_point}")
    # ParaView's point: on the picked cell, where the ray enters it.
    found, world = on_surface[pixel]
    if not found:
        failures.append(f"{pixel}: ConvertDisplayToPointOnSurface is False over the surface")
        continue
    for axis, low in enumerate((i, j, k)):
        if not (low - 1e-6 <= index_of(world, axis) <= low + 1 + 1e-6):
            failures.append(f"{pixel}: ParaView's point {world} is outside the cell {(i, j, k)}")
    gap = math.dist(world, position)
    along = sum((p - w) * d for p, w, d in zip(position, world, view.GetActiveCamera().GetDirectionOfProjection()))
    if gap > diagonal + 1e-9 or along < -1e-9:
        failures.append(f"{pixel}: ParaView's point {world} is {gap} from the exact {position}")
    worst = max(worst, gap)

hits, misses = len(exact), len(grid) - len(exact)
print(f"{hits} pixels on the surface, {misses} on the background; ParaView's point is at most "
      f"{worst:.4g} from the exact point ({worst / diagonal:.2f} cell diagonals)")
if hits < 250 or misses < 60:
    failures.append("the grid does not cover both the surface and the background")
# The picker keeps the view's renderer: released before ParaView closes the view's window.
del picker, renderer
if failures:
    sys.exit("\n".join(failures[:20]))
