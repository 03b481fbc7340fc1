"""Print the --solid-bounds arguments of paraview/check.py for a scene, from the scene's own
numbers: the domain box for the container (walls.box; the side walls span it whole even
with an open top), each boundary.obstacles box, and for boundary.solids a box's corners, a
sphere's centre +- radius, or an STL's vertex bounds read here from the file (binary or
ASCII, as float32 as STL stores them) times its scale plus its offset.

    /usr/bin/python3 tests/solids_expect.py SCENE.yaml    # one argument a line

Only the scene kinds the ParaView tests use are known; anything else is an error.
"""
import os
import sys

import numpy as np
import yaml


def stl_vertices(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:5] == b"solid" and b"facet" in data[:1024]:
        v = [line.split()[1:4] for line in data.decode().splitlines()
             if line.strip().startswith("vertex")]
        return np.array(v, dtype=np.float32)
    n = int(np.frombuffer(data[80:84], dtype="<u4")[0])
    rec = np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    return np.frombuffer(data[84:84 + 50 * n], dtype=rec)["v"].reshape(-1, 3)


def bounds(scene_path):
    with open(scene_path) as f:
        sc = yaml.safe_load(f)
    dim = int(sc["scene"]["dimension"])
    out = {}
    walls = sc.get("walls", {})
    if walls.get("planes"):
        raise SystemExit("walls.planes: not handled here")
    if walls.get("box", True):
        d = sc["domain"]
        out[0] = [v for a in range(dim) for v in (float(d["lo"][a]), float(d["hi"][a]))]
    boundary = sc.get("boundary", {})
    obstacles = boundary.get("obstacles", [])
    for k, o in enumerate(obstacles):
        out[k + 1] = [v for a in range(dim) for v in (float(o["lo"][a]), float(o["hi"][a]))]
    shapes = {s["name"]: s for s in sc.get("geometry", {}).get("shapes", [])}
    for s, solid in enumerate(boundary.get("solids", [])):
        sh = shapes[solid["shape"]]
        if sh["type"] == "box":
            b = [v for a in range(dim) for v in (float(sh["lo"][a]), float(sh["hi"][a]))]
        elif sh["type"] == "sphere":
            c, r = sh["centre"], float(sh["radius"])
            b = [v for a in range(dim) for v in (c[a] - r, c[a] + r)]
        elif sh["type"] == "stl":
            v = stl_vertices(os.path.join(os.path.dirname(os.path.abspath(scene_path)),
                                          sh["file"])).astype(float)
            v = v * float(sh.get("scale", 1.0)) + np.array(sh.get("offset", [0, 0, 0]), float)
            b = [x for a in range(3) for x in (v[:, a].min(), v[:, a].max())]
        else:
            raise SystemExit("shape type %s: not handled here" % sh["type"])
        out[len(obstacles) + 1 + s] = b
    return out


if __name__ == "__main__":
    for k, b in sorted(bounds(sys.argv[1]).items()):
        print("--solid-bounds")
        print("%d:%s" % (k, ",".join(repr(float(x)) for x in b)))
