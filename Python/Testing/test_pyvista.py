"""isokd.pyvista.add_isosurface against what it must draw: the plain-VTK pipeline's pixels on
the same camera and lights, the analytic colours of flat, nested, translucent spheres, colours
sampled from a colour map, PyVista's name/remove_actor/scalar bar behaviour, and bad input
(TypeError / ValueError, nothing added).

    ISOKD_PYTHON_PACKAGE=<build>/lib/python3/dist-packages <pyvista venv>/bin/python test_pyvista.py
"""
import os
import subprocess
import sys
import unittest

PACKAGE = os.environ["ISOKD_PYTHON_PACKAGE"]
sys.path.insert(0, PACKAGE)

import matplotlib  # noqa: E402
import numpy  # noqa: E402
import pyvista  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume, vtkWindowToImageFilter  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

from isokd import vtkIsoRayCastMapper  # noqa: E402
from isokd.pyvista import add_isosurface, enable_isosurface_picking  # noqa: E402

SIZE = 240


def balls():
    """Distance to the centre of [-1, 1]^3 on 41^3 points: spheres of radius r at iso r."""
    volume = pyvista.ImageData(dimensions=(41, 41, 41), spacing=(0.05, 0.05, 0.05), origin=(-1, -1, -1))
    volume.point_data["distance"] = numpy.linalg.norm(volume.points, axis=1)
    return volume


def plotter():
    return pyvista.Plotter(off_screen=True, window_size=(SIZE, SIZE))


def picture(p):
    return p.screenshot(return_img=True).astype(int)


class AddIsosurface(unittest.TestCase):
    def test_same_pixels_as_the_plain_vtk_pipeline(self):
        volume = balls()
        p = plotter()
        add_isosurface(p, volume, [0.55], color="tan")
        mine = picture(p)
        # The plain pipeline: the same mapper settings, the plotter's camera and lights.
        renderer = vtkRenderer()
        renderer.SetBackground(p.renderer.GetBackground())
        mapper = vtkIsoRayCastMapper()
        mapper.SetInputData(volume)
        actor = vtkVolume()
        actor.SetMapper(mapper)
        prop = actor.GetProperty()
        prop.ShadeOn()
        prop.GetIsoSurfaceValues().SetValue(0, 0.55)
        prop.GetRGBTransferFunction(0).AddRGBPoint(0.55, *pyvista.Color("tan").float_rgb)
        prop.GetScalarOpacity(0).AddPoint(0.55, 1.0)
        renderer.AddVolume(actor)
        renderer.GetActiveCamera().DeepCopy(p.camera)
        renderer.AutomaticLightCreationOff()
        for light in p.renderer.lights:
            renderer.AddLight(light)
        window = vtkRenderWindow()
        window.SetOffScreenRendering(1)
        window.SetSize(SIZE, SIZE)
        window.SetMultiSamples(p.ren_win.GetMultiSamples())
        window.AddRenderer(renderer)
        window.Render()
        grab = vtkWindowToImageFilter()
        grab.SetInput(window)
        grab.Update()
        plain = vtk_to_numpy(grab.GetOutput().GetPointData().GetScalars()).reshape(SIZE, SIZE, -1)[::-1, :, :3]
        surface = numpy.any(numpy.abs(mine - mine[0, 0]) > 8, axis=2)
        self.assertGreater(surface.mean(), 0.05)
        self.assertLessEqual(int(numpy.abs(mine - plain.astype(int)).max()), 2)

    def test_colours_and_translucency_per_surface(self):
        # Flat colours: an opaque green ball (r 0.3) in a red one (r 0.6). The centre pixel's ray
        # crosses the red surface once before the green, a rim pixel's twice (in and out).
        red, green, white = numpy.array([255, 0, 0]), numpy.array([0, 128, 0]), numpy.array([255, 255, 255])
        for alpha in (1.0, 0.3):
            p = plotter()
            add_isosurface(p, balls(), [0.3, 0.6], color=["green", "red"], opacity=[1.0, alpha], shade=False)
            image = picture(p)
            centre = image[SIZE // 2, SIZE // 2]
            expected_centre = alpha * red + (1 - alpha) * green
            expected_rim = alpha * red + (1 - alpha) * alpha * red + (1 - alpha) ** 2 * white
            # The rim: just inside the red ball's silhouette on the middle row.
            row = image[SIZE // 2]
            covered = numpy.nonzero(numpy.any(numpy.abs(row - image[0, 0]) > 8, axis=1))[0]
            rim = row[covered.max() - 2]
            self.assertLessEqual(numpy.abs(centre - expected_centre).max(), 2, (alpha, centre))
            self.assertLessEqual(numpy.abs(rim - expected_rim).max(), 2, (alpha, rim))

    def test_colours_from_a_colour_map(self):
        volume = balls()
        low, high = volume.get_data_range("distance")
        for iso in (0.3, 0.7):
            p = plotter()
            add_isosurface(p, volume, iso, cmap="viridis", shade=False)
            centre = picture(p)[SIZE // 2, SIZE // 2]
            expected = 255 * numpy.array(matplotlib.colormaps["viridis"]((iso - low) / (high - low))[:3])
            self.assertLessEqual(numpy.abs(centre - expected).max(), 3, (iso, centre, expected))

    def test_name_replaces_and_remove_actor_removes(self):
        p = plotter()
        background = picture(p)
        volume = balls()
        first = add_isosurface(p, volume, 0.5, name="iso")
        second = add_isosurface(p, volume, 0.4, name="iso")
        self.assertIsNot(first, second)
        self.assertEqual(p.renderer.GetVolumes().GetNumberOfItems(), 1)
        self.assertEqual(p.actors["iso"], second)
        self.assertGreater(numpy.abs(picture(p) - background).max(), 8)
        self.assertTrue(p.remove_actor(second))
        self.assertEqual(p.renderer.GetVolumes().GetNumberOfItems(), 0)
        self.assertEqual(int(numpy.abs(picture(p) - background).max()), 0)

    def test_camera_is_reset_to_the_volume_and_scalar_bar_shown(self):
        p = plotter()
        volume = balls()
        volume.origin = (10.0, 0.0, 0.0)
        add_isosurface(p, volume, 0.5, show_scalar_bar=True)
        picture(p)
        self.assertLess(numpy.linalg.norm(numpy.array(p.camera.focal_point) - numpy.array(volume.center)), 1e-6)
        self.assertIn("distance", p.scalar_bars)

    def test_picking_gives_the_exact_surface_point(self):
        # PyVista's own plotters have an interactor off screen too: clicks are simulated on it.
        p = pyvista.Plotter(off_screen=True, window_size=(SIZE, SIZE))
        add_isosurface(p, balls(), 0.6, color="tan")
        p.show(auto_close=False)
        points = []
        enable_isosurface_picking(p, lambda point, picker: points.append((point, picker.GetPickNormal())),
                                  left_clicking=True, use_picker=True)
        p.iren._mouse_left_button_click(SIZE // 2 + 10, SIZE // 2 - 7)
        self.assertEqual(len(points), 1)
        point, normal = points[0]
        self.assertLess(abs(numpy.linalg.norm(point) - 0.6), 3e-3)  # the sampled distance field's error
        self.assertGreater(numpy.dot(normal, point) / numpy.linalg.norm(point), 0.99)
        self.assertTrue(numpy.array_equal(p.picked_point, point))
        self.assertIn("_picked_point", p.actors)
        p.iren._mouse_left_button_click(2, 2)  # the background: no callback
        self.assertEqual(len(points), 1)
        p.disable_picking()
        p.close()

    def test_importing_isokd_does_not_import_pyvista(self):
        code = "import sys; sys.path.insert(0, %r); import isokd; sys.exit('pyvista' in sys.modules)" % PACKAGE
        self.assertEqual(subprocess.call([sys.executable, "-c", code]), 0)

    def test_bad_input_raises_and_adds_nothing(self):
        volume = balls()
        cells_only = pyvista.ImageData(dimensions=(4, 4, 4))
        cells_only.cell_data["c"] = numpy.arange(27.0)
        cases = [
            (TypeError, "image data", dict(mesh=pyvista.Sphere(), isosurfaces=0.5)),
            (TypeError, "image data", dict(mesh=volume.cast_to_unstructured_grid(), isosurfaces=0.5)),
            (ValueError, "cell data only", dict(mesh=cells_only, isosurfaces=0.5)),
            (ValueError, "no point array 'nope'", dict(mesh=volume, isosurfaces=0.5, scalars="nope")),
            (ValueError, "finite", dict(mesh=volume, isosurfaces=[0.5, float("nan")])),
            (ValueError, "finite", dict(mesh=volume, isosurfaces=float("inf"))),
            (ValueError, "no iso-value", dict(mesh=volume, isosurfaces=[])),
            (ValueError, "[0, 1]", dict(mesh=volume, isosurfaces=0.5, opacity=1.5)),
            (ValueError, "[0, 1]", dict(mesh=volume, isosurfaces=[0.3, 0.5], opacity=[0.5, -0.1])),
            (ValueError, "3 color values for 2", dict(mesh=volume, isosurfaces=[0.3, 0.5], color=["r", "g", "b"])),
            (ValueError, "method", dict(mesh=volume, isosurfaces=0.5, method="cubic")),
            (TypeError, "unexpected keyword", dict(mesh=volume, isosurfaces=0.5, colour="red")),
            (ValueError, "ambient_occlusion", dict(mesh=volume, isosurfaces=0.5, ambient_occlusion=300)),
            (ValueError, "ambient_occlusion", dict(mesh=volume, isosurfaces=0.5, ambient_occlusion=2.5)),
        ]
        for error, text, arguments in cases:
            p = plotter()
            with self.assertRaises(error, msg=text) as caught:
                add_isosurface(p, **arguments)
            self.assertIn(text, str(caught.exception))
            self.assertEqual(len(str(caught.exception).splitlines()), 1)
            self.assertEqual(p.renderer.GetVolumes().GetNumberOfItems(), 0, text)
            self.assertEqual(len(p.actors), 0, text)


def ball_over_floor():
    """A ball of radius 0.3 hovering 0.12 over the floor z = -0.62, as one distance field (iso 0)."""
    volume = pyvista.ImageData(dimensions=(41, 41, 41), spacing=(0.05, 0.05, 0.05), origin=(-1, -1, -1))
    points = volume.points
    ball = numpy.linalg.norm(points - numpy.array([0.0, 0.0, -0.2]), axis=1) - 0.3
    volume.point_data["distance"] = numpy.minimum(ball, points[:, 2] + 0.62)
    return volume


class ShadowsAndAmbientOcclusion(unittest.TestCase):
    def render(self, **options):
        p = plotter()
        p.camera_position = [(2.0, -2.0, 3.0), (0.0, 0.0, -0.4), (0.0, 0.0, 1.0)]
        p.remove_all_lights()
        p.add_light(pyvista.Light(position=(0.3, 0.2, 5.0), focal_point=(0.0, 0.0, 0.0), light_type="scene light"))
        actor = add_isosurface(p, ball_over_floor(), 0.0, color=(0.45, 0.45, 0.45), **options)
        return p, actor.GetMapper(), picture(p)

    def test_shadows_darken_only_and_follow_the_renderers_flag(self):
        _, plain_mapper, plain = self.render()
        p, mapper, shadowed = self.render(shadows=True)
        self.assertEqual(plain_mapper.GetLastOcclusionRays(), 0)
        self.assertGreater(mapper.GetLastOcclusionRays(), 1000)
        self.assertTrue((shadowed <= plain).all(), "a shadow only takes light away")
        self.assertGreater(int((shadowed < plain).any(axis=2).sum()), 200, "the ball's shadow on the floor")
        # The renderer's UseShadows turns them on too, to the same pixels.
        q, _, _ = self.render()
        q.renderer.SetUseShadows(True)
        q.render()
        self.assertTrue((picture(q) == shadowed).all())
        self.assertIn("Shadows: On", str(mapper))

    def test_ambient_occlusion_darkens_where_the_ball_meets_the_floor(self):
        _, _, plain = self.render()
        _, mapper, occluded = self.render(ambient_occlusion=8)
        self.assertTrue((occluded <= plain).all(), "occlusion only takes ambient and diffuse light away")
        self.assertGreater(int((occluded < plain).any(axis=2).sum()), 200)
        self.assertIn("AmbientOcclusionSamples: 8", str(mapper))


if __name__ == "__main__":
    unittest.main(verbosity=2)
