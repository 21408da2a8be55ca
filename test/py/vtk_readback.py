"""Reading an export back as ParaView does, with VTK's own XML readers (python3-vtk9):
the test helpers of test_export.py and graph_checks.py."""
import os
import xml.etree.ElementTree as ET

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def read_vtp(path):
    """{'points': (n, 3), 'lines': (m, 2) point ids, 'point': {name: array},
    'cell': {name: array}, 'field': {name: array}} of one .vtp file."""
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    if r.GetErrorCode() != 0 or r.GetOutput() is None:
        raise AssertionError("VTK cannot read %s" % path)
    poly = r.GetOutput()
    out = {"points": np.zeros((0, 3)), "point": {}, "cell": {}, "field": {}}
    if poly.GetPoints() is not None:
        out["points"] = vtk_to_numpy(poly.GetPoints().GetData())
    lines = poly.GetLines()
    if lines is not None and lines.GetNumberOfCells():
        conn = vtk_to_numpy(lines.GetConnectivityArray())
        out["lines"] = conn.reshape(-1, 2)
    else:
        out["lines"] = np.zeros((0, 2), int)
    out["verts"] = poly.GetVerts().GetNumberOfCells() if poly.GetVerts() is not None else 0
    for key, data in (("point", poly.GetPointData()), ("cell", poly.GetCellData()),
                      ("field", poly.GetFieldData())):
        for k in range(data.GetNumberOfArrays()):
            a = data.GetArray(k)
            out[key][a.GetName()] = vtk_to_numpy(a)
    out["cells"] = poly.GetNumberOfCells()
    return out


def read_pvd(path):
    """[(time, file path)] of a .pvd collection, in its order."""
    root = ET.parse(path).getroot()
    assert root.get("type") == "Collection", path
    d = os.path.dirname(path)
    return [(float(e.get("timestep")), os.path.join(d, e.get("file")))
            for e in root.iter("DataSet")]


def contact_force_on_i(c):
    """Force on body i of every contact cell, from its parts: (elastic + damping +
    cohesive) n + tangential t, t = (-n_y, n_x)."""
    n = c["cell"]["normal"][:, :2]
    t = np.column_stack([-n[:, 1], n[:, 0]])
    total = c["cell"]["normal_elastic"] + c["cell"]["normal_damping"] + c["cell"]["cohesive"]
    return total[:, None] * n + c["cell"]["tangential"][:, None] * t
