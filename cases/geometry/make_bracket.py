"""Writes bracket.stl: a CAD-like part for the STL cases, in millimetres.

A 16 mm thick plate whose outline is a 30 mm wide strip 50 mm long closed by a half disk of
radius 15 mm (so 65 mm long in all), with two bolt holes of diameter 8 mm at the clamped end
(centres (10, 8) and (10, 22)) and a lightening hole of diameter 10 mm at (45, 15). The outline
is triangulated with its holes (`triangle`), the triangulation copied to z = 0 and z = 16, and
the boundary edges joined by walls: a closed surface, triangles counter-clockwise seen from
outside. Its enclosed volume is printed (the polygonal outline's area times 16).

    pip install numpy triangle && python3 cases/geometry/make_bracket.py
"""

import math
import struct
from pathlib import Path

import numpy as np
import triangle

SEGMENT = 1.0  # mm, largest boundary segment
THICKNESS = 16.0


def arc(centre, radius, start, end):
    """Points on the arc from angle `start` to `end` (radians), end excluded."""
    n = max(3, math.ceil(abs(end - start) * radius / SEGMENT))
    return [(centre[0] + radius * math.cos(start + (end - start) * k / n),
             centre[1] + radius * math.sin(start + (end - start) * k / n)) for k in range(n)]


def line(a, b):
    """Points on the segment from a to b, b excluded."""
    n = max(1, math.ceil(math.dist(a, b) / SEGMENT))
    return [(a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n) for k in range(n)]


def loop(points, offset):
    return [(offset + k, offset + (k + 1) % len(points)) for k in range(len(points))]


outer = (line((0, 0), (50, 0)) + arc((50, 15), 15, -math.pi / 2, math.pi / 2)
         + line((50, 30), (0, 30)) + line((0, 30), (0, 0)))
holes = [((10, 8), 4.0), ((10, 22), 4.0), ((45, 15), 5.0)]
vertices, segments = list(outer), loop(outer, 0)
for centre, radius in holes:
    ring = arc(centre, radius, 0.0, 2 * math.pi)
    segments += loop(ring, len(vertices))
    vertices += ring
plan = triangle.triangulate(
    {"vertices": vertices, "segments": segments, "holes": [c for c, _ in holes]}, "pq30")
xy, faces = plan["vertices"], plan["triangles"]
u, v = xy[faces[:, 1]] - xy[faces[:, 0]], xy[faces[:, 2]] - xy[faces[:, 0]]
area = 0.5 * (u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
faces[area < 0] = faces[area < 0][:, [0, 2, 1]]

n = len(xy)
points = np.vstack([np.c_[xy, np.zeros(n)], np.c_[xy, np.full(n, THICKNESS)]])
triangles = [f[[0, 2, 1]] for f in faces] + [f + n for f in faces]
# A boundary edge a → b of a counter-clockwise plan triangle has the part on its left.
count = {}
for f in faces:
    for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0])):
        count[(min(a, b), max(a, b))] = count.get((min(a, b), max(a, b)), 0) + 1
for f in faces:
    for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0])):
        if count[(min(a, b), max(a, b))] == 1:
            triangles += [np.array([a, b, b + n]), np.array([a, b + n, a + n])]

out = Path(__file__).with_name("bracket.stl")
with open(out, "wb") as f:
    f.write(b"nodal bracket, millimetres".ljust(80, b" "))
    f.write(struct.pack("<I", len(triangles)))
    for t in triangles:
        p = points[t]
        normal = np.cross(p[1] - p[0], p[2] - p[0])
        normal /= np.linalg.norm(normal)
        f.write(struct.pack("<12fH", *normal, *p[0], *p[1], *p[2], 0))
print(f"{out}: {len(triangles)} triangles, enclosed volume {area.__abs__().sum() * THICKNESS:.6f} mm^3")
