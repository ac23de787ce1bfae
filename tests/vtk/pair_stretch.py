#!/usr/bin/env python3
"""The largest stretch of a particle pair at the edge of a hole, against the median there.

Usage: pair_stretch.py OUTPUT_DIR [CX CY R] [--fe LARGEST MEDIAN --tolerance T]

Reads the first and the last frame of <case>.pvd with the real VTK reader. A reference pair is
two particles whose reference positions X = x − u are closer than 1.5 h; a pair is at the edge of
the hole of centre (CX, CY) and radius R (default: 0.3 0.1 0.04, the hole of
cases/plate_hole_stretched.toml) when both its particles lie within 2 h of the circle. Prints
the median and the largest stretch |x_j − x_i| / |X_j − X_i| of those pairs at the last frame and
their ratio, which stays near 1 when no pair opens (issue 14 asks for at most 1.5).

With --fe, exits with status 1 unless the largest and the median stretch are within the relative
tolerance T of LARGEST and MEDIAN, the figures of a finite-element solution mapped onto the same
pairs (tests/reference/fe_plate_hole.py prints them).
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


def edge_stretches(reference, x, centre, radius, h, moved=None):
    """The stretches |x_j - x_i| / |X_j - X_i| of the reference pairs closer than 1.5 h whose two
    particles lie within 2 h of the circle (centre, radius). `x` gives the current position of
    every particle; or, with `moved`, a callable mapping the edge particles' reference positions
    to current ones."""
    index = np.flatnonzero(np.abs(np.linalg.norm(reference - centre, axis=1) - radius) < 2.0 * h)
    current = moved(reference[index]) if moved is not None else x[index]
    stretches = []
    for a in range(len(index)):
        for b in range(a + 1, len(index)):
            rest = np.linalg.norm(reference[index[b]] - reference[index[a]])
            if rest < 1.5 * h:
                stretches.append(np.linalg.norm(current[b] - current[a]) / rest)
    return np.array(stretches)


def main():
    args = sys.argv[1:]
    expected = None
    if "--fe" in args:
        k = args.index("--fe")
        if "--tolerance" not in args or len(args) < k + 3:
            raise SystemExit(__doc__)
        t = args.index("--tolerance")
        expected = (float(args[k + 1]), float(args[k + 2]), float(args[t + 1]))
        args = [a for i, a in enumerate(args) if not (k <= i <= k + 2 or t <= i <= t + 1)]
    if len(args) not in (1, 4):
        raise SystemExit(__doc__)
    directory = Path(args[0])
    centre, radius = (np.array([0.3, 0.1]), 0.04)
    if len(args) == 4:
        centre, radius = np.array([float(args[1]), float(args[2])]), float(args[3])
    summary = json.loads((directory / "summary.json").read_text())
    h = summary["spacing"]
    files = [e.get("file") for e in ET.parse(directory / f"{summary['case']}.pvd").iter("DataSet")]
    x, reference = read(directory / files[-1])
    stretches = edge_stretches(reference, x, centre, radius, h)
    median, largest = np.median(stretches), stretches.max()
    print(f"pairs {len(stretches)} median {median:.4f} largest {largest:.4f} ratio {largest / median:.4f}")
    if expected is not None:
        fe_largest, fe_median, tolerance = expected
        errors = (largest / fe_largest - 1.0, median / fe_median - 1.0)
        print(f"against the finite elements: largest {errors[0]:+.2%}, median {errors[1]:+.2%}")
        if max(abs(e) for e in errors) > tolerance:
            raise SystemExit(f"{directory}: the pair stretch is off the finite elements by more than {tolerance:.0%}")


if __name__ == "__main__":
    main()
