#!/usr/bin/env python3
"""Writes mjcf/robots/urdf/meshes/spatula_blade.stl, the spatula robot's blade (binary STL,
which MuJoCo reads natively; stdlib only).

The blade is a convex trapezoidal prism in its link frame: the back edge at x = 0 spans
y = -0.05..0.05, the front edge at x = 0.04 flares to y = -0.09..0.09, 0.03 m thick
(z = -0.015..0.015). Convex on purpose: MuJoCo collides with a mesh's convex hull, so a
concave blade would not push the way it looks. Faces wind counter-clockwise seen from outside.
"""
import pathlib
import struct

BACK, FRONT, LENGTH, HALF_T = 0.05, 0.09, 0.04, 0.015
# Bottom face (z = -t) corners 0..3, top face (z = +t) corners 4..7, counter-clockwise from above.
corners = [(0.0, -BACK), (LENGTH, -FRONT), (LENGTH, FRONT), (0.0, BACK)]
v = [(x, y, -HALF_T) for x, y in corners] + [(x, y, HALF_T) for x, y in corners]
faces = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7)]  # bottom (seen from below), top
for i in range(4):
    j = (i + 1) % 4
    faces += [(i, j, j + 4), (i, j + 4, i + 4)]  # the four sides


def normal(a, b, c):
    u = [b[k] - a[k] for k in range(3)]
    w = [c[k] - a[k] for k in range(3)]
    n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
    s = sum(x * x for x in n) ** 0.5
    return tuple(x / s for x in n)


out = pathlib.Path(__file__).resolve().parent.parent / "mjcf/robots/urdf/meshes/spatula_blade.stl"
with open(out, "wb") as f:
    f.write(b"nudge spatula blade (scripts/make_spatula_blade.py)".ljust(80, b" "))
    f.write(struct.pack("<I", len(faces)))
    for a, b, c in faces:
        f.write(struct.pack("<3f", *normal(v[a], v[b], v[c])))
        for p in (v[a], v[b], v[c]):
            f.write(struct.pack("<3f", *p))
        f.write(b"\0\0")
print(f"wrote {out} ({len(faces)} triangles)")
