"""Two iso-surfaces of a CT head in PyVista with IsoKD: translucent skin over opaque bone.

    <pyvista venv>/bin/python Examples/pyvista_isosurface.py build/lib/python3/dist-packages \
        ../shared/data/headsq.vti head.png [--check]

(installed: no package folder needed, `import isokd` finds it; the first argument may then be
"-"). --check: the picture must show a surface, and the bone seen through the skin.
"""
import sys

import numpy
import pyvista

if sys.argv[1] != "-":
    sys.path.insert(0, sys.argv[1])
from isokd.pyvista import add_isosurface  # noqa: E402

head = pyvista.read(sys.argv[2])


def draw(surfaces, png=None):
    plotter = pyvista.Plotter(off_screen=True, window_size=(600, 600))
    plotter.set_background("black")
    add_isosurface(plotter, head, [iso for iso, _, _ in surfaces], color=[c for _, c, _ in surfaces],
                   opacity=[o for _, _, o in surfaces], name="head")
    plotter.camera_position = "xz"
    plotter.camera.elevation = 15
    plotter.camera.azimuth = 200
    image = plotter.screenshot(png, return_img=True)
    plotter.close()
    return image.astype(int)


skin, bone = (500.0, "peachpuff", 0.35), (1150.0, "ivory", 1.0)
picture = draw([skin, bone], sys.argv[3])
print("wrote", sys.argv[3])
if "--check" in sys.argv:
    covered = numpy.any(picture > 8, axis=2).mean()
    through = numpy.any(numpy.abs(picture - draw([skin])) > 8, axis=2).mean()
    print("surface %.1f%% of the picture; the bone changes %.1f%% of it" % (100 * covered, 100 * through))
    if covered < 0.05 or through < 0.01:
        sys.exit("the head or its bone is missing from the picture")
