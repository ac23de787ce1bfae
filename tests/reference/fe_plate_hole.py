#!/usr/bin/env python3
"""A finite-element reference for cases/plate_hole_stretched.toml: the quasi-static plate with a
hole stretched to 50 %, plane-strain neo-Hookean, P1 triangles, Newton on load steps.

Usage: fe_plate_hole.py [NODAL_OUTPUT_DIR] [--area A]

Needs numpy, scipy and triangle (pip install numpy scipy triangle); not run in CI.

The energy is nodal's compressible neo-Hookean in plane strain,
psi = mu/2 (tr C - 2) - mu ln J + lam/2 (ln J)^2 with the 2D F, E = 1e6, nu = 0.3. The plate
[0, 0.6] x [0, 0.2] less the disk of centre (0.3, 0.1) and radius 0.04 is held (u_x = 0) on
x < 0.03 and pulled (u_x = d) on x > 0.57, both free laterally (one node's u_y is pinned), d from
0 to 0.3 in load steps. Prints the pulled reaction per unit thickness at the end.

Given the output folder of a nodal run of the case, it also maps the run's reference pairs
through the FE displacement and prints the pair-stretch figures that tests/vtk/pair_stretch.py
prints for the run: pairs closer than 1.5 h whose two particles lie within 2 h of the hole's
edge, their median and largest stretch |x_j - x_i| / |X_j - X_i| and the ratio.
"""
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
import triangle
from scipy.spatial import cKDTree

E, NU = 1.0e6, 0.3
LAM = E * NU / ((1 + NU) * (1 - 2 * NU))
MU = E / (2 * (1 + NU))
LENGTH, WIDTH, CENTRE, RADIUS = 0.6, 0.2, np.array([0.3, 0.1]), 0.04
HELD, PULLED, PULL = 0.03, 0.57, 0.3


def mesh(area):
    segments = 256
    angle = 2 * np.pi * np.arange(segments) / segments
    hole = CENTRE + RADIUS * np.column_stack([np.cos(angle), np.sin(angle)])
    box = np.array([[0, 0], [LENGTH, 0], [LENGTH, WIDTH], [0, WIDTH]], float)
    vertices = np.vstack([box, hole])
    edges = [[i, (i + 1) % 4] for i in range(4)]
    edges += [[4 + i, 4 + (i + 1) % segments] for i in range(segments)]
    t = triangle.triangulate(
        {"vertices": vertices, "segments": np.array(edges), "holes": [CENTRE]}, f"pq30a{area:.12f}"
    )
    return t["vertices"], t["triangles"]


def shape_gradients(x, tri):
    """Per triangle: the area and the gradients of the three P1 shape functions (n x 3 x 2)."""
    p = x[tri]
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    det = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    inv = np.empty((len(tri), 2, 2))
    inv[:, 0, 0], inv[:, 0, 1] = d2[:, 1] / det, -d2[:, 0] / det
    inv[:, 1, 0], inv[:, 1, 1] = -d1[:, 1] / det, d1[:, 0] / det
    reference = np.array([[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]])
    return 0.5 * np.abs(det), np.einsum("ak,nkj->naj", reference, inv)


def assemble(x, tri, area, grad, u):
    """Residual (internal force) and tangent stiffness of the neo-Hookean energy at u."""
    ue = u[tri]  # n x 3 x 2
    f = np.eye(2) + np.einsum("nai,naj->nij", ue, grad)
    j = np.linalg.det(f)
    if np.any(j <= 0):
        raise FloatingPointError("inverted element")
    finv = np.linalg.inv(f)
    finvt = finv.transpose(0, 2, 1)
    lnj = np.log(j)
    p = MU * (f - finvt) + (LAM * lnj)[:, None, None] * finvt
    force = area[:, None, None] * np.einsum("nij,naj->nai", p, grad)
    eye = np.eye(2)
    # A_iJkL = mu d_ik d_JL + (mu - lam ln J) Finv_Li Finv_Jk + lam Finv_Ji Finv_Lk
    a = (
        MU * np.einsum("ik,JL->iJkL", eye, eye)[None]
        + (MU - LAM * lnj)[:, None, None, None, None] * np.einsum("nLi,nJk->niJkL", finv, finv)
        + LAM * np.einsum("nJi,nLk->niJkL", finv, finv)
    )
    k = area[:, None, None, None, None] * np.einsum("niJkL,naJ,nbL->naibk", a, grad, grad)
    dofs = (2 * tri[:, :, None] + np.arange(2)[None, None, :]).reshape(len(tri), 6)
    rows = np.repeat(dofs, 6, axis=1).ravel()
    cols = np.tile(dofs, (1, 6)).ravel()
    stiffness = sp.csr_matrix((k.reshape(len(tri), 36).ravel(), (rows, cols)), shape=(2 * len(x),) * 2)
    residual = np.zeros(2 * len(x))
    np.add.at(residual, dofs.ravel(), force.reshape(-1))
    return residual, stiffness


def solve(area, steps=30):
    x, tri = mesh(area)
    area_e, grad = shape_gradients(x, tri)
    held = np.flatnonzero(x[:, 0] < HELD)
    pulled = np.flatnonzero(x[:, 0] > PULLED)
    pin = held[np.argmin(np.abs(x[held, 1] - 0.5 * WIDTH) + x[held, 0])]
    fixed = np.concatenate([2 * held, 2 * pulled, [2 * pin + 1]])
    free = np.setdiff1d(np.arange(2 * len(x)), fixed)
    # The first guess of every step: the last solution scaled to the new pull (the first: a
    # uniform stretch between the bands), so that no element starts inverted.
    u = np.zeros((len(x), 2))
    u[:, 0] = np.clip((x[:, 0] - HELD) / (PULLED - HELD), 0.0, 1.0) * PULL / steps
    for step in range(1, steps + 1):
        d = PULL * step / steps
        if step > 1:
            u *= step / (step - 1)
        u[pulled, 0] = d
        u[held, 0] = 0.0
        for _ in range(30):
            r, k = assemble(x, tri, area_e, grad, u)
            norm = np.linalg.norm(r[free])
            if norm < 1e-9 * E * WIDTH:
                break
            du = spla.spsolve(k[free][:, free].tocsc(), -r[free])
            flat = u.reshape(-1)
            flat[free] += du
            u = flat.reshape(-1, 2)
        else:
            raise RuntimeError(f"Newton did not converge at d = {d}")
    r, _ = assemble(x, tri, area_e, grad, u)
    reaction = r[2 * pulled].sum()
    return x, tri, u, reaction


def interpolate(x, tri, u, points):
    """P1 interpolation of u at points (each must lie in a triangle of the mesh)."""
    centroids = x[tri].mean(axis=1)
    tree = cKDTree(centroids)
    _, candidates = tree.query(points, k=16)
    out = np.empty((len(points), 2))
    for n, (p, cs) in enumerate(zip(points, candidates)):
        for c in cs:
            a, b, d = x[tri[c]]
            m = np.column_stack([b - a, d - a])
            s, t = np.linalg.solve(m, p - a)
            if s >= -1e-12 and t >= -1e-12 and s + t <= 1 + 1e-12:
                ua, ub, ud = u[tri[c]]
                out[n] = ua + s * (ub - ua) + t * (ud - ua)
                break
        else:
            raise ValueError(f"point {p} is in no triangle")
    return out


def nodal_reference_positions(directory):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

    summary = json.loads((directory / "summary.json").read_text())
    files = [e.get("file") for e in ET.parse(directory / f"{summary['case']}.pvd").iter("DataSet")]
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(str(directory / files[0]))
    reader.Update()
    return vtk_to_numpy(reader.GetOutput().GetPoints().GetData())[:, :2], summary


def main():
    args = sys.argv[1:]
    area = 2e-6
    if "--area" in args:
        k = args.index("--area")
        area = float(args[k + 1])
        del args[k : k + 2]
    x, tri, u, reaction = solve(area)
    print(f"FE: {len(x)} nodes, {len(tri)} triangles, pulled reaction {reaction:.6e} N/m at d = {PULL}")
    if not args:
        return
    reference, summary = nodal_reference_positions(Path(args[0]))
    h = summary["spacing"]
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "vtk"))
    from pair_stretch import edge_stretches

    stretches = edge_stretches(
        reference, None, CENTRE, RADIUS, h, moved=lambda p: p + interpolate(x, tri, u, p)
    )
    median, largest = np.median(stretches), stretches.max()
    print(f"FE on the run's pairs: pairs {len(stretches)} median {median:.4f} largest {largest:.4f} ratio {largest / median:.4f}")
    print(f"nodal pulled reaction: {summary['metrics'].get('reaction_pulled_x', float('nan')):.6e} N/m")


if __name__ == "__main__":
    main()
