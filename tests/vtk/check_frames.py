#!/usr/bin/env python3
"""Reads nodal output with the real VTK reader (the `vtk` package from PyPI).

Usage: check_frames.py OUTPUT_DIR [OUTPUT_DIR ...]

For each output directory: parses summary.json, opens <case>.pvd, reads every frame it lists
with vtkXMLPolyDataReader, and checks that the point count of the last frame equals
summary["nodes"] and that every frame carries the arrays node_id, volume, neighbour_count
with one value per point. Exits 1 on the first failure, printing what differs.
"""
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

REQUIRED = ("node_id", "volume", "neighbour_count")


def read_frame(path):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    if reader.GetErrorCode() != 0:
        raise SystemExit(f"{path}: VTK reader error {reader.GetErrorCode()}")
    return reader.GetOutput()


def check(directory):
    directory = Path(directory)
    summary = json.loads((directory / "summary.json").read_text())
    pvd = directory / f"{summary['case']}.pvd"
    frames = [d.get("file") for d in ET.parse(pvd).getroot().iter("DataSet")]
    if not frames:
        raise SystemExit(f"{pvd}: lists no frame")
    for name in frames:
        data = read_frame(pvd.parent / name)
        n = data.GetNumberOfPoints()
        point_data = data.GetPointData()
        for array in REQUIRED:
            values = point_data.GetArray(array)
            if values is None:
                raise SystemExit(f"{name}: no point array {array!r}")
            if values.GetNumberOfTuples() != n:
                raise SystemExit(f"{name}: {array!r} has {values.GetNumberOfTuples()} values for {n} points")
        ids = point_data.GetArray("node_id")
        if n and (ids.GetValue(0) != 0 or ids.GetValue(n - 1) != n - 1):
            raise SystemExit(f"{name}: node_id does not run from 0 to {n - 1}")
    if n != summary["nodes"]:
        raise SystemExit(f"{directory}: last frame has {n} points, summary.json says {summary['nodes']}")
    print(f"{directory}: {len(frames)} frame(s), {n} points, arrays ok")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    for d in sys.argv[1:]:
        check(d)
