#!/usr/bin/env python3
"""The largest stretch of a particle pair at the edge of a hole, against the median there.

Usage: pair_stretch.py OUTPUT_DIR [CX CY R]

Reads the first and the last frame of <case>.pvd with the real VTK reader. A reference pair is
two particles whose reference positions X = x − u are closer than 1.5 h; a pair is at the edge of
the hole of centre (CX, CY) and radius R (default: 0.3 0.1 0.04, the hole of
cases/plate_hole_stretched.toml) when both its particles lie within 2 h of the circle. Prints
the median and the largest stretch |x_j − x_i| / |X_j − X_i| of those pairs at the last frame and
their ratio, which stays near 1 when no pair opens (issue 14 asks for at most 1.5).
"""
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def read(path):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    x = vtk_to_numpy(reader.GetOutput().GetPoints().GetData())[:, :2]
    u = vtk_to_numpy(reader.GetOutput().GetPointData().GetArray("displacement"))[:, :2]
    return x, x - u


def main():
    if len(sys.argv) not in (2, 5):
        raise SystemExit(__doc__)
    directory = Path(sys.argv[1])
    centre, radius = (np.array([0.3, 0.1]), 0.04)
    if len(sys.argv) == 5:
        centre, radius = np.array([float(sys.argv[2]), float(sys.argv[3])]), float(sys.argv[4])
    summary = json.loads((directory / "summary.json").read_text())
    h = summary["spacing"]
    files = [e.get("file") for e in ET.parse(directory / f"{summary['case']}.pvd").iter("DataSet")]
    x, reference = read(directory / files[-1])
    edge = np.abs(np.linalg.norm(reference - centre, axis=1) - radius) < 2.0 * h
    index = np.flatnonzero(edge)
    stretches = []
    for a in range(len(index)):
        for b in range(a + 1, len(index)):
            i, j = index[a], index[b]
            rest = np.linalg.norm(reference[j] - reference[i])
            if rest < 1.5 * h:
                stretches.append(np.linalg.norm(x[j] - x[i]) / rest)
    stretches = np.array(stretches)
    median, largest = np.median(stretches), stretches.max()
    print(f"pairs {len(stretches)} median {median:.4f} largest {largest:.4f} ratio {largest / median:.4f}")


if __name__ == "__main__":
    main()
