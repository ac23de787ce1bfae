#!/usr/bin/env python3
"""Per frame of an updated-Lagrangian run: how compatible the current cloud is.

Usage: dual_one_current.py OUTPUT_DIR [XMIN XMAX]

Reads every frame of <case>.pvd with the real VTK reader and prints, over the particles whose
reference position X = x − u has XMIN < X_0 < XMAX (default: all), the time, the volume-weighted
RMS of each component of `dual_one_current` (the ∇*1 of the current gradient, which has no
boundary terms, so free surfaces contribute their outward area vector over the volume) and the
mean Jacobian of the integrated F. On cases/tension_bar_stabilised.toml with 0.1 0.9 the axial
component stays below 0.1, against 1 to 2 with the uniform pressure off.
"""
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def frames(directory):
    name = json.loads((directory / "summary.json").read_text())["case"]
    pvd = ET.parse(directory / f"{name}.pvd")
    for entry in pvd.iter("DataSet"):
        yield float(entry.get("timestep")), directory / entry.get("file")


def main():
    if len(sys.argv) not in (2, 4):
        raise SystemExit(__doc__)
    directory = Path(sys.argv[1])
    window = (float(sys.argv[2]), float(sys.argv[3])) if len(sys.argv) == 4 else None
    axes = "xyz"
    for time, path in frames(directory):
        reader = vtkXMLPolyDataReader()
        reader.SetFileName(str(path))
        reader.Update()
        data = reader.GetOutput().GetPointData()
        array = lambda name: vtk_to_numpy(data.GetArray(name))
        if data.GetArray("dual_one_current") is None:
            raise SystemExit(f"{path}: no dual_one_current (not an updated-Lagrangian run)")
        x = vtk_to_numpy(reader.GetOutput().GetPoints().GetData())
        reference = x - array("displacement")
        keep = np.ones(len(x), bool)
        if window:
            keep = (reference[:, 0] > window[0]) & (reference[:, 0] < window[1])
        weight = array("volume")[keep] / array("volume")[keep].sum()
        dual = array("dual_one_current")[keep]
        rms = np.sqrt((weight[:, None] * dual**2).sum(axis=0))
        dimension = 3 if np.ptp(reference[:, 2]) > 0 else 2
        columns = " ".join(f"rms_{axes[a]} {rms[a]:.3g}" for a in range(dimension))
        print(f"t {time:.4g} {columns} J {array('jacobian')[keep].mean():.4f}")


if __name__ == "__main__":
    main()
