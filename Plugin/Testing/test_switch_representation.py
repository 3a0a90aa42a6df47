"""What a user does: open engine.vti, switch its representation to "IsoKD Ray Cast", nothing
else. The view must show a shaded surface at once: the representation colours by the first
point array (as ParaView does for "Volume"), turns shading on and keeps the mid-range
iso-value. Choices made before switching (another array, iso-values) are kept. An iso-value
that ParaView proposed from active scalars other than the traced colour array is moved into
the traced array's range (also when the colour array changes).

    pvpython|pvbatch test_switch_representation.py <IsoKD.so> <engine.vti> <out.png>
    gui_screenshot.sh <paraview> <pvpython> test_switch_representation.py <out.png> <IsoKD.so> <engine.vti>
        (the GUI: the script sets up the window and writes its checks to a file; the harness
        then dumps the whole ParaView window with xwd, and `pvpython test_switch_representation.py
        --check-screenshot <dump.xwd> <out.png> <checks file>` checks that picture)

The picture is checked for a surface (at least 5% of the view) that is shaded (the grey levels
of its pixels spread: standard deviation above 12 of 255; an unshaded silhouette has 0).
"""
import os
import shlex
import subprocess
import sys

if os.environ.get("ISOKD_TEST_ARGS"):  # the GUI (paraview --script) passes no arguments
    sys.argv = ["test_switch_representation.py"] + shlex.split(os.environ["ISOKD_TEST_ARGS"])

import json  # noqa: E402

import numpy  # noqa: E402

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)


def set_up(plugin, data, gui):
    """The user's session; returns the view."""
    from paraview.simple import (Calculator, GetActiveViewOrCreate, LoadPlugin, Render, SetActiveSource, Show,
                                 Wavelet, XMLImageDataReader)
    LoadPlugin(plugin, remote=False, ns=globals())
    view = GetActiveViewOrCreate("RenderView")
    if not gui:
        view.ViewSize = [400, 400]
    view.OrientationAxesVisibility = 0
    view.Background = [0.1, 0.1, 0.15]  # a colour nothing else in the window has
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    reader = XMLImageDataReader(FileName=[data])
    SetActiveSource(reader)  # the properties panel shows this display's properties, IsoKD's among them
    display = Show(reader, view)
    display.SetRepresentationType("IsoKD Ray Cast")  # the only user action
    view.ResetCamera()
    Render(view)
    check(display.ColorArrayName[1] == "density", "colour array %s, expected density" % display.ColorArrayName)
    check(display.Shade == 1, "Shade %s, expected 1" % display.Shade)
    check(len(display.IsosurfaceValues) == 1 and 0 < display.IsosurfaceValues[0] < 255,
          "iso-values %s, expected one inside the data range" % list(display.IsosurfaceValues))

    # A choice made before switching is kept.
    wavelet = Wavelet()
    other = Show(wavelet, view)
    other.Visibility = 0
    other.ColorArrayName = ["POINTS", "RTData"]
    other.IsosurfaceValues = [150.0]
    other.SetRepresentationType("IsoKD Ray Cast")
    check(other.ColorArrayName[1] == "RTData" and list(other.IsosurfaceValues) == [150.0],
          "the user's array/iso-values were replaced: %s %s" % (other.ColorArrayName, list(other.IsosurfaceValues)))

    # Active scalars that are not the traced colour array (-RTData): ParaView proposes an
    # iso-value from the active scalars' range, where RTData has none (once an empty view). The
    # representation moves it into the traced array's range, also when the colour array changes;
    # values of which one can be drawn stay as the user set them.
    negated = Calculator(Input=wavelet, Function="-RTData", ResultArrayName="negated")
    third = Show(negated, view)
    third.Visibility = 0
    third.SetRepresentationType("IsoKD Ray Cast")
    traced, active = negated.PointData["RTData"].GetRange(), negated.PointData["negated"].GetRange()
    check(third.ColorArrayName[1] == "RTData" and len(third.IsosurfaceValues) == 1
          and traced[0] <= third.IsosurfaceValues[0] <= traced[1],
          "iso-values %s outside the traced RTData %s" % (list(third.IsosurfaceValues), traced))
    third.ColorArrayName = ["POINTS", "negated"]
    check(len(third.IsosurfaceValues) == 1 and active[0] <= third.IsosurfaceValues[0] <= active[1],
          "after colouring by 'negated' %s: iso-values %s" % (active, list(third.IsosurfaceValues)))
    third.IsosurfaceValues = [-100.0, 5000.0]
    third.ColorArrayName = ["POINTS", "negated"]
    check(list(third.IsosurfaceValues) == [-100.0, 5000.0],
          "the user's drawable iso-values were replaced: %s" % list(third.IsosurfaceValues))
    SetActiveSource(reader)
    Render(view)
    return view


def read_xwd(path):
    """RGB pixels of an xwd dump (ZPixmap, 3 or 4 bytes a pixel with colour masks, as Xvfb writes it)."""
    raw = open(path, "rb").read()
    header = numpy.frombuffer(raw[:100], dtype=">u4")
    size, width, height = int(header[0]), int(header[4]), int(header[5])
    byte_order, bits, line = int(header[7]), int(header[11]), int(header[12])
    masks, colors = header[14:17], int(header[19])
    start, step = size + 12 * colors, bits // 8
    if step not in (3, 4) or line < step * width:
        raise ValueError("xwd: %d bits a pixel, %d bytes a line for %d pixels not handled" % (bits, line, width))
    rows = numpy.frombuffer(raw[start:start + line * height], dtype=numpy.uint8).reshape(height, line)
    pixel_bytes = rows[:, :step * width].reshape(height, width, step).astype(numpy.uint32)
    order = range(step) if byte_order == 0 else reversed(range(step))  # 0: least significant byte first
    pixels = sum(pixel_bytes[:, :, k] << (8 * n) for n, k in enumerate(order))
    channels = []
    for mask in masks:
        shift = (int(mask) & -int(mask)).bit_length() - 1
        channels.append(((pixels & int(mask)) >> shift).astype(numpy.uint8))
    return numpy.dstack(channels)


def write_png(rgb, path):
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter
    image = vtkImageData()
    image.SetDimensions(rgb.shape[1], rgb.shape[0], 1)
    flat = numpy.ascontiguousarray(rgb[::-1]).reshape(-1, 3)
    image.GetPointData().SetScalars(numpy_to_vtk(flat, deep=1))
    writer = vtkPNGWriter()
    writer.SetInputData(image)
    writer.SetFileName(path)
    writer.Write()


def read_png(path):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    width, height, _ = image.GetDimensions()
    pixels = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(height, width, -1)
    return pixels[::-1, :, :3]


def check_picture(rgb, background):
    """A surface in the view (the box spanned by the pixels of its background colour), shaded;
    returns that box (top, bottom, left, right), None when the background is not found."""
    is_background = numpy.all(numpy.abs(rgb.astype(int) - numpy.array(background)) <= 1, axis=2)
    rows, columns = numpy.nonzero(is_background)
    check(len(rows) > 1000, "no view background (%s) found in the picture" % background)
    if len(rows) <= 1000:
        return None
    top, bottom, left, right = rows.min(), rows.max() + 1, columns.min(), columns.max() + 1
    box = rgb[top:bottom, left:right].astype(float)
    inside = ~is_background[top:bottom, left:right]
    surface = box[inside]
    fraction = len(surface) / float(inside.size)
    grey = surface.mean(axis=1) if len(surface) else numpy.zeros(1)
    print("view %dx%d; surface: %.1f%% of it, grey level mean %.1f, standard deviation %.1f"
          % (box.shape[1], box.shape[0], 100 * fraction, grey.mean(), grey.std()))
    check(fraction > 0.05, "the view shows no surface (%.2f%% of it)" % (100 * fraction))
    check(grey.std() > 12, "the surface is not shaded (grey level deviation %.1f)" % grey.std())
    return top, bottom, left, right


def finish(result=None):
    verdict = "passed" if not failures else "failed: " + "; ".join(failures)
    print(verdict)
    if result:
        with open(result, "w") as out:
            out.write(verdict + "\n")
    if failures:
        raise SystemExit(verdict)


if sys.argv[1] == "--check-screenshot":
    # After the GUI run: the window dump, the checks the GUI script wrote.
    dump, png, checks = sys.argv[2], sys.argv[3], sys.argv[4]
    state = json.load(open(checks))
    failures.extend(state["failures"])
    rgb = read_xwd(dump)
    write_png(rgb, png)
    box = check_picture(rgb, state["background"])
    # Nothing covers the view: its region on the screen is the picture the view renders.
    rendered = read_png(state["view"])
    if box is not None:
        top, left = box[0], box[2]
        shown = rgb[top:top + rendered.shape[0], left:left + rendered.shape[1]]
        same = numpy.all(numpy.abs(shown.astype(int) - rendered[:shown.shape[0], :shown.shape[1]]) <= 2, axis=2)
        print("the view on the screen: %dx%d, %.1f%% of it as rendered (%dx%d)"
              % (shown.shape[1], shown.shape[0], 100 * same.mean(), rendered.shape[1], rendered.shape[0]))
        check(shown.shape == rendered.shape and same.mean() > 0.98,
              "the view on the screen is not the rendered view (covered by a dialog?)")
    finish()
elif os.environ.get("ISOKD_TEST_READY"):
    # In the GUI: set up, then leave the window to the event loop; the harness takes the picture.
    from paraview.simple import SaveScreenshot
    view = set_up(sys.argv[1], sys.argv[2], True)
    rendered = os.environ["ISOKD_TEST_READY"] + ".view.png"
    SaveScreenshot(rendered, view)  # the view alone, at its size on the screen
    with open(os.environ["ISOKD_TEST_READY"], "w") as out:
        json.dump({"failures": failures, "background": [int(round(255 * c)) for c in view.Background],
                   "view": rendered}, out)
else:
    from paraview.simple import Delete, SaveScreenshot
    view = set_up(sys.argv[1], sys.argv[2], False)
    png = sys.argv[3]
    SaveScreenshot(png, view, ImageResolution=[400, 400])
    check_picture(read_png(png), [int(round(255 * c)) for c in view.Background])
    Delete(view)  # release the view (and its OpenGL resources) while its context still exists
    del view
    finish()
