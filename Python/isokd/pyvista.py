"""IsoKD from PyVista: exact iso-surfaces of image data in a ``pyvista.Plotter``.

    import pyvista
    from isokd.pyvista import add_isosurface
    plotter = pyvista.Plotter()
    add_isosurface(plotter, volume, [0.3, 0.6], color=["white", "red"], opacity=[1.0, 0.4])
    plotter.show()

PyVista's ``add_volume`` has no iso-surface mode; this adds a ``vtkVolume`` whose mapper is
IsoKD's ``vtkIsoRayCastMapper`` (CPU ray casting, exact trilinear intersection, min/max kD-tree)
and behaves like PyVista's own ``add_*`` methods (``name``, ``reset_camera``, the scalar bar,
``plotter.remove_actor``); ``enable_isosurface_picking`` picks the exact surface point under the
mouse. Importing ``isokd`` alone does not import PyVista; this module does.
"""
import math
import numbers

import numpy

import pyvista
from pyvista.plotting.volume import Volume

from .IsoKDRendering import vtkIsoPicker, vtkIsoRayCastMapper

METHODS = {
    "exact": vtkIsoRayCastMapper.EXACT,
    "neubauer": vtkIsoRayCastMapper.NEUBAUER,
    "linear": vtkIsoRayCastMapper.LINEAR,
    "midpoint": vtkIsoRayCastMapper.MIDPOINT,
}


def _image_data(mesh):
    """The mesh as pyvista.ImageData, or TypeError naming what is accepted."""
    if not isinstance(mesh, pyvista.DataSet):
        try:
            mesh = pyvista.wrap(mesh)
        except (NotImplementedError, TypeError, ValueError):
            pass
    if not isinstance(mesh, pyvista.ImageData):
        raise TypeError("add_isosurface traces image data (pyvista.ImageData or vtkImageData), not %s"
                        % type(mesh).__name__)
    return mesh


def _point_scalars(mesh, scalars):
    """The name of the point array to trace, or ValueError in one line."""
    names = list(mesh.point_data.keys())
    if not names:
        raise ValueError("the mesh has no point arrays%s: IsoKD traces point scalars"
                         % (" (cell data only)" if mesh.cell_data.keys() else ""))
    if scalars is None:
        active = mesh.point_data.active_scalars_name
        return active if active in names else names[0]
    if not isinstance(scalars, str) or scalars not in names:
        raise ValueError("no point array %r (the mesh has: %s)" % (scalars, ", ".join(names)))
    return scalars


def _per_surface(values, count, what, check):
    """One value per surface from a single value or a list of `count`, each passed through `check`."""
    if isinstance(values, (str, numbers.Number)) or values is None or (
            isinstance(values, (tuple, list)) and len(values) in (3, 4)
            and all(isinstance(v, numbers.Number) for v in values) and what == "color"):
        values = [values] * count
    values = list(values)
    if len(values) != count:
        raise ValueError("%d %s values for %d iso-surfaces" % (len(values), what, count))
    return [check(v) for v in values]


def _opacity(value):
    if not isinstance(value, numbers.Number) or not 0.0 <= float(value) <= 1.0:
        raise ValueError("opacities must lie in [0, 1], got %r" % (value,))
    return float(value)


def add_isosurface(plotter, mesh, isosurfaces, scalars=None, color=None, cmap=None, opacity=1.0, shade=True,
                   method="exact", shadows=False, ambient_occlusion=0, name=None, reset_camera=None,
                   show_scalar_bar=False, scalar_bar_args=None, **kwargs):
    """Add exact iso-surfaces of `mesh` to `plotter`; returns the ``vtkVolume`` added.

    isosurfaces: one iso-value or a list. scalars: a point array's name (default: the active
    scalars, else the first point array). color: one colour or one per surface (anything
    ``pyvista.Color`` accepts); without it the surfaces take ``cmap`` (default: the theme's) at
    their iso-values over the array's range. opacity: one value or one per surface, in [0, 1].
    method: "exact", "neubauer", "linear" or "midpoint". name, reset_camera, pickable, render,
    culling, show_scalar_bar, scalar_bar_args: as in PyVista's ``add_volume``. shadows: hard
    shadows from the plotter's lights on the exact surface; ambient_occlusion: rays per hit (0:
    off, at most 256). Bad input raises TypeError or ValueError and adds nothing.
    """
    mesh = _image_data(mesh)
    array = _point_scalars(mesh, scalars)
    values = [isosurfaces] if isinstance(isosurfaces, numbers.Number) else list(isosurfaces)
    if not values:
        raise ValueError("no iso-value given")
    for value in values:
        if not isinstance(value, numbers.Number) or not math.isfinite(value):
            raise ValueError("iso-values must be finite numbers, got %r" % (value,))
    if method not in METHODS:
        raise ValueError("method must be one of %s, got %r" % (", ".join(METHODS), method))
    opacities = _per_surface(opacity, len(values), "opacity", _opacity)
    if color is not None:
        colors = _per_surface(color, len(values), "color", lambda c: pyvista.Color(c).float_rgb)
    else:
        low, high = mesh.get_data_range(array, preference="point")
        lookup = pyvista.LookupTable(cmap if cmap is not None else plotter.theme.cmap)
        lookup.scalar_range = (low, high) if high > low else (low, low + 1.0)
        colors = [tuple(lookup.map_value(v, opacity=False)) for v in values]
    if isinstance(ambient_occlusion, bool) or not isinstance(ambient_occlusion, numbers.Integral) \
            or not 0 <= ambient_occlusion <= 256:
        raise ValueError("ambient_occlusion takes 0 to 256 rays per hit, got %r" % (ambient_occlusion,))
    options = {key: kwargs.pop(key) for key in ("pickable", "render", "culling") if key in kwargs}
    if kwargs:
        raise TypeError("add_isosurface got unexpected keyword arguments: %s" % ", ".join(sorted(kwargs)))

    mapper = vtkIsoRayCastMapper()
    mapper.SetInputData(mesh)
    mapper.SetScalarModeToUsePointFieldData()
    mapper.SelectScalarArray(array)
    mapper.SetIntersectionMethod(METHODS[method])
    mapper.SetShadows(bool(shadows))
    mapper.SetAmbientOcclusionSamples(int(ambient_occlusion))
    volume = Volume()
    volume.SetMapper(mapper)
    prop = volume.GetProperty()
    prop.SetShade(bool(shade))
    # The surfaces' colours and opacities at their iso-values: the colour and scalar opacity
    # functions take them there (constant just around each value, so nothing is interpolated).
    colour_function, opacity_function = prop.GetRGBTransferFunction(0), prop.GetScalarOpacity(0)
    colour_function.RemoveAllPoints()
    opacity_function.RemoveAllPoints()
    for n, value in enumerate(values):
        prop.GetIsoSurfaceValues().SetValue(n, float(value))
        colour_function.AddRGBPoint(float(value), *colors[n])
        opacity_function.AddPoint(float(value), opacities[n])
    actor, _ = plotter.add_actor(volume, reset_camera=reset_camera, name=name, **options)
    if show_scalar_bar:
        # PyVista's scalar bar reads `lookup_table` and `scalar_range` from the mapper it is given.
        lookup = pyvista.LookupTable(cmap if cmap is not None else plotter.theme.cmap)
        lookup.scalar_range = mesh.get_data_range(array, preference="point")
        mapper.lookup_table, mapper.scalar_range = lookup, lookup.scalar_range
        plotter.add_scalar_bar(**dict({"title": array, "mapper": mapper}, **(scalar_bar_args or {})))
    return actor


def enable_isosurface_picking(plotter, callback=None, left_clicking=False, show_point=True, color="pink",
                              point_size=10, use_picker=False):
    """Pick the exact iso-surface point under the mouse (right click, or left with left_clicking).

    As PyVista's ``enable_surface_point_picking``, but through IsoKD's ``vtkIsoPicker``: the point
    is where the surface drawn by ``add_isosurface`` lies under the mouse, not a sample nor a
    bounding box. ``callback(point)`` (or ``callback(point, picker)`` with use_picker: the
    picker also gives GetPickNormal(), GetIsoSurfaceIndex(), GetCellIJK(), GetVolume()) is called
    on a hit; the point is also ``plotter.picked_point`` and, with show_point, drawn.
    ``plotter.disable_picking()`` ends it. Returns the picker.
    """
    plotter._validate_picker_not_in_use()
    picker = vtkIsoPicker()
    plotter.iren.picker = picker

    def picked(picker, event):
        if picker.GetVolume() is None:
            return
        point = numpy.array(picker.GetPickPosition())
        plotter._picked_point = point  # what PyVista's picked_point returns
        if show_point:
            with plotter.iren.poked_subplot():
                plotter.add_mesh(pyvista.PolyData(point), color=color, point_size=point_size, name="_picked_point",
                                 pickable=False, reset_camera=False, render_points_as_spheres=True)
        if callback is not None:
            if use_picker:
                callback(point, picker)
            else:
                callback(point)

    picker.AddObserver("EndPickEvent", picked)
    plotter._init_click_picking_callback(left_clicking=left_clicking)
    plotter._picker_in_use = True
    return picker
