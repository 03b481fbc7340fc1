#!/usr/bin/env python3
"""Writes obstacle.stl (ASCII STL) for stl_obstacle_3d.yaml: a square pillar 0.12 m wide and
0.2 m high, turned 45 degrees about z so that an edge faces the flow, standing on the floor
at (0.9, 0.2). 12 triangles, outward normals, every edge shared by two triangles.
Usage: python3 make_obstacle_stl.py [OUT]  (default: obstacle.stl beside this script)."""
import math
import os
import sys

cx, cy, half, height = 0.9, 0.2, 0.06, 0.2
r = half * math.sqrt(2.0)  # centre to a vertical edge
ring = [(cx + r * math.cos(a), cy + r * math.sin(a))
        for a in (0.0, 0.5 * math.pi, math.pi, 1.5 * math.pi)]
lo = [(x, y, 0.0) for x, y in ring]
hi = [(x, y, height) for x, y in ring]
tris = []
for i in range(4):
    j = (i + 1) % 4
    tris += [(lo[i], lo[j], hi[j]), (lo[i], hi[j], hi[i])]  # sides, counter-clockwise
tris += [(lo[0], lo[2], lo[1]), (lo[0], lo[3], lo[2])]      # floor, facing down
tris += [(hi[0], hi[1], hi[2]), (hi[0], hi[2], hi[3])]      # top, facing up


def normal(a, b, c):
    u = [b[k] - a[k] for k in range(3)]
    v = [c[k] - a[k] for k in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    s = math.sqrt(sum(x * x for x in n))
    return [x / s for x in n]


out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "obstacle.stl")
with open(out, "w") as f:
    f.write("solid obstacle\n")
    for t in tris:
        f.write("  facet normal %.9g %.9g %.9g\n    outer loop\n" % tuple(normal(*t)))
        for v in t:
            f.write("      vertex %.9g %.9g %.9g\n" % v)
        f.write("    endloop\n  endfacet\n")
    f.write("endsolid obstacle\n")
