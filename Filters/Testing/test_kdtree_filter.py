"""pvpython test: the wrapped filter imports from the build tree and attaches its tree.

Usage: pvpython test_kdtree_filter.py <build>/lib/python3/dist-packages <volume.vti> <scratch dir>
"""
import os
import sys

sys.path.insert(0, sys.argv[1])
import isokd  # noqa: E402
from isokd import vtkIsoKdTreeFilter  # noqa: E402

# `import isokd` exposes every wrapped module: the filter, the mapper and the representation.
for name in ("vtkIsoKdTreeFilter", "vtkIsoRayCastMapper", "vtkIsoRayCastRepresentation"):
    if not hasattr(isokd, name):
        sys.exit("isokd does not expose %s" % name)
from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLImageDataWriter  # noqa: E402

reader = vtkXMLImageDataReader()
reader.SetFileName(sys.argv[2])
tree = vtkIsoKdTreeFilter()
tree.SetInputConnection(reader.GetOutputPort())
tree.SetSplitMethodToHybrid()
tree.SetIsoValue(0.5)
tree.Update()
nodes = tree.GetOutput().GetFieldData().GetArray("IsoKD.KdTree.Nodes")
assert nodes is not None, "no tree attached"
assert nodes.GetNumberOfTuples() == tree.GetNumberOfNodes() > 1, (nodes.GetNumberOfTuples(), tree.GetNumberOfNodes())
assert tree.GetMaximumDepth() > 3
assert tree.GetNumberOfBuilds() == 1

# The tree survives a binary .vti round trip with the same nodes.
path = os.path.join(sys.argv[3], "python_tree.vti")
writer = vtkXMLImageDataWriter()
writer.SetInputConnection(tree.GetOutputPort())
writer.SetFileName(path)
writer.SetDataModeToBinary()
assert writer.Write() == 1
back = vtkXMLImageDataReader()
back.SetFileName(path)
back.Update()
stored = back.GetOutput().GetFieldData().GetArray("IsoKD.KdTree.Nodes")
assert stored.GetNumberOfTuples() == nodes.GetNumberOfTuples()
assert all(stored.GetTuple4(i) == nodes.GetTuple4(i) for i in range(0, nodes.GetNumberOfTuples(), 7))
print("vtkIsoKdTreeFilter from Python: %d nodes, depth %d" % (tree.GetNumberOfNodes(), tree.GetMaximumDepth()))
