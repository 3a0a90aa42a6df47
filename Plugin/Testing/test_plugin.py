"""The IsoKD ParaView plugin from Python: LoadPlugin, the "IsoKD kD-Tree" filter, the "IsoKD Ray
Cast" representation on engine.vti beside an outline and a slice, SaveScreenshot, and a
comparison with the baseline through vtkTesting.

    pvpython|pvbatch test_plugin.py <IsoKD.so> <engine.vti> <out.png> [-V baseline.png -T dir]
             [--server HOST:PORT]
    PV_PLUGIN_CONFIG_FILE=<prefix>/.../isokd.plugins.xml pvbatch test_plugin.py installed:<prefix> ...
        (no LoadPlugin: ParaView must already have loaded IsoKD from that installed tree)
    mpirun -np 2 pvbatch --mpi test_plugin.py ...   (each rank renders its piece; IceT composites)
    ISOKD_TEST_ARGS="..." ISOKD_TEST_RESULT=file paraview --script=test_plugin.py --exit   (the GUI)
"""
import os
import shlex
import sys

if os.environ.get("ISOKD_TEST_ARGS"):  # the GUI (paraview --script) passes no arguments
    sys.argv = ["test_plugin.py"] + shlex.split(os.environ["ISOKD_TEST_ARGS"])

from paraview.simple import (Connect, CreateView, GetActiveViewOrCreate, GetColorTransferFunction,  # noqa: E402
                             LoadPlugin, Render, SaveScreenshot, Show, Slice, XMLImageDataReader)

plugin, data, png = sys.argv[1], sys.argv[2], sys.argv[3]
if plugin.startswith("installed:"):
    # Loaded at start-up from ParaView's plugin configuration: it must come from the installed tree.
    import paraview.simple
    from paraview import servermanager
    prefix = os.path.realpath(plugin[len("installed:"):])
    info = servermanager.vtkSMProxyManager.GetProxyManager().GetPluginManager().GetLocalInformation()
    loaded = [info.GetPluginFileName(i) for i in range(info.GetNumberOfPlugins())
              if info.GetPluginName(i) == "IsoKD" and info.GetPluginLoaded(i)]
    if not loaded or not os.path.realpath(loaded[0]).startswith(prefix + os.sep):
        sys.exit("IsoKD was not loaded from %s at start-up (loaded: %s)" % (prefix, loaded))
    print("IsoKD loaded at start-up from", loaded[0])
    IsoKDkDTree = paraview.simple.IsoKDkDTree
else:
    if "--server" in sys.argv:
        host, port = sys.argv[sys.argv.index("--server") + 1].split(":")
        Connect(host, int(port))
        LoadPlugin(plugin, remote=True, ns=globals())
    LoadPlugin(plugin, remote=False, ns=globals())

reader = XMLImageDataReader(FileName=[data])
reader.UpdatePipeline()
tree = IsoKDkDTree(Input=reader)  # noqa: F821  (defined by LoadPlugin)
tree.SplitMethod = "Surface Area Heuristic"
tree.SAHIsoValue = 120.0

# In the GUI the view must be the one of the window's layout.
gui = bool(os.environ.get("ISOKD_TEST_ARGS"))
view = GetActiveViewOrCreate("RenderView") if gui else CreateView("RenderView")
view.ViewSize = [400, 400]
view.OrientationAxesVisibility = 0
view.Background = [0.1, 0.1, 0.15]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass

surface = Show(tree, view)
surface.SetRepresentationType("IsoKD Ray Cast")
surface.ColorArrayName = ["POINTS", "density"]
colors = GetColorTransferFunction("density")
colors.ApplyPreset("Cool to Warm", True)
surface.LookupTable = colors
surface.IsosurfaceValues = [120.0]
surface.Shade = 1
surface.IsoKDThreads = 2
surface.IsoKDGridCellSize = 6

slice = Slice(Input=reader)  # another representation in the same view: depth must composite
slice.SliceType.Origin = [128.0, 128.0, 64.0]
slice.SliceType.Normal = [0.0, 0.0, 1.0]
sliceDisplay = Show(slice, view)
if gui:
    from paraview.simple import Hide3DWidgets

    Hide3DWidgets(proxy=slice.SliceType)
sliceDisplay.ColorArrayName = ["POINTS", ""]
sliceDisplay.DiffuseColor = [0.3, 0.8, 0.4]

outline = Show(reader, view)
outline.SetRepresentationType("Outline")

view.ResetCamera()
camera = view.GetActiveCamera()
camera.Elevation(30)
camera.Azimuth(30)
camera.OrthogonalizeViewUp()
Render(view)
# Every mapper setting reaches the representation (in-process sessions: its VTK object is here).
from paraview import servermanager  # noqa: E402

if not servermanager.ActiveConnection.IsRemote():
    active = surface.GetClientSideObject().GetActiveRepresentation()
    # (PrintSelf: the wrapping of IsoKD's module need not be importable here)
    if active.GetClassName() != "vtkIsoRayCastRepresentation" or "GridCellSize: 6\n" not in str(active):
        sys.exit("IsoKDGridCellSize did not reach the representation:\n%s" % active)
SaveScreenshot(png, view, ImageResolution=[400, 400])
print("wrote", png)

passed = True
if "-V" in sys.argv:
    from vtkmodules.vtkTestingRendering import vtkTesting
    testing = vtkTesting()
    for argument in sys.argv[sys.argv.index("-V"):sys.argv.index("-V") + 4]:
        testing.AddArgument(argument)
    passed = testing.RegressionTest(png, 0.05) == vtkTesting.PASSED

if os.environ.get("ISOKD_TEST_RESULT"):
    with open(os.environ["ISOKD_TEST_RESULT"], "w") as result:
        result.write("passed\n" if passed else "failed\n")
if not gui:
    from paraview.simple import Delete

    Delete(view)  # release the view (and its OpenGL resources) while its context still exists
    del view
    if not passed:
        raise SystemExit("the image differs from the baseline")
