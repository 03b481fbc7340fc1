#!/usr/bin/python3
"""2D hydrostatic tank: the settled pressure profile against p = rho_0 g (H - z).

Runs drivers/scenes/hydrostatic_tank.yaml (refdata/README.md's set-up: tank 2 x 1, depth
H = 0.9, g = 1, rho_0 = 1000, spacing 0.02) with the graphics scheme, walls by geometric
collision only, or --scene hydrostatic_tank_wcsph.yaml (the weakly-compressible scheme with
wall particles), and compares the last snapshot's fluid pressures with the exact profile
(wall particles, /particles/boundary = 1, are left out).

Definitions (h = the snapshot's kernel support, 2 h = 0.08 here; s = spacing; z = height
above the floor; L = tank width; P = rho_0 g H = 900 Pa):
  interior RMS   sqrt(mean((p - rho_0 g (H - z))^2)) / P over particles farther than 2 h
                 from the floor, both side walls and the free surface (the surface taken at
                 the settled top: max z + s/2)
  bottom value   mean p of particles with z < s and 2 h < x < L - 2 h, divided by P
                 (reported as that ratio minus 1; the exact mean at those particles' heights
                 is printed beside it)
  gradient       least-squares slope of p against depth over the interior, / (rho_0 g)
  wall layer     mean p / exact of particles within one spacing of a side wall, and of the
                 floor layer at the corners (within 2 h of a side wall), to show the deficit
                 a wall without boundary particles leaves
H is the initial depth 0.9 (the mass, hence the weight, is fixed); the settled top is
printed, and the interior RMS is also given against the settled depth.
The run's kinetic energy (from the energy log) shows whether it settled.

Writes to --out:
  hydrostatic_particles.csv   x, z, p, p_exact, class (interior / floor / side / surface)
  hydrostatic_history.csv     per snapshot: t, bottom ratio, interior RMS, top
  hydrostatic_summary.csv     the metrics
  hydrostatic.png             p against depth: particles and the exact line
  run/                        the program's outputs
Prints the metrics last.

usage: hydrostatic.py --sph PATH [--scene FILE] [--out DIR] [--threads 1] [--set KEY=VALUE ...]
"""
import argparse
import csv
import glob
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
SCENE = REPO / "drivers" / "scenes" / "hydrostatic_tank.yaml"
H = 0.9
G = 1.0
L = 2.0
TARGET_BOTTOM = 0.02
TARGET_INTERIOR = 0.03
SETTLED = 1e-3  # final kinetic energy over its peak below which the run counts as settled
# ... or over the column's potential energy scale M g H (2 x the initial potential energy):
# a run that starts at rest in its hydrostatic state has only a tiny peak to compare with.
SETTLED_ABS = 1e-5


def analyse(path, spacing):
    with h5py.File(path, "r") as f:
        t = float(f.attrs["time"])
        sup = float(f.attrs["kernel_support"])
        rho0 = float(f.attrs["rest_density"])
        x = f["particles/position"][:]
        p = f["particles/pressure"][:]
        if "boundary" in f["particles"]:
            fluid = f["particles/boundary"][:] == 0
            x, p = x[fluid], p[fluid]
    P = rho0 * G * H
    z = x[:, 1]
    top = z.max() + 0.5 * spacing
    pex = rho0 * G * (H - z)
    pex_top = rho0 * G * (top - z)
    side = (x[:, 0] < 2 * sup) | (x[:, 0] > L - 2 * sup)
    interior = (~side) & (z > 2 * sup) & (z < top - 2 * sup)
    floor = (z < spacing) & ~side
    corner = (z < spacing) & side
    wall1 = (x[:, 0] < spacing) | (x[:, 0] > L - spacing)
    surface = z > top - 2 * sup
    on_wall = ((x[:, 0] < 0.1 * spacing) | (x[:, 0] > L - 0.1 * spacing)) & (z > spacing)
    m = dict(
        t=t, support=sup, rho0=rho0, P=P, top=top, n=len(z),
        n_interior=int(interior.sum()), n_floor=int(floor.sum()),
        interior_rms=math.sqrt(np.mean((p[interior] - pex[interior]) ** 2)) / P,
        interior_rms_top=math.sqrt(np.mean((p[interior] - pex_top[interior]) ** 2)) / P,
        interior_bias=np.mean(p[interior] - pex[interior]) / P,
        # least-squares p = a (H - z) + b over the interior: a / (rho_0 g) is the gradient
        # the scheme needs to hold the column, 1 when exact
        interior_slope=np.polyfit(H - z[interior], p[interior], 1)[0] / (rho0 * G),
        bottom_ratio=p[floor].mean() / P,
        bottom_exact_ratio=pex[floor].mean() / P,
        side_ratio=p[wall1 & (z > spacing)].sum() / pex[wall1 & (z > spacing)].sum(),
        # particles the collision put back onto a side wall plane (within 0.1 s of it)
        n_on_wall=int(on_wall.sum()),
        on_wall_ratio=(p[on_wall].sum() / pex[on_wall].sum()) if on_wall.any() else float("nan"),
        off_wall_ratio=p[wall1 & ~on_wall & (z > spacing)].sum()
        / pex[wall1 & ~on_wall & (z > spacing)].sum(),
        corner_ratio=p[corner].mean() / P,
        surface_mean=p[surface & ~side].mean(),
        surface_exact=pex[surface & ~side].mean(),
    )
    cls = np.where(interior, "interior", np.where(z < spacing, "floor",
                   np.where(side, "side", np.where(surface, "surface", "other"))))
    return m, x, p, pex, cls


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sph", default=str(REPO / "build" / "drivers" / "sph"))
    ap.add_argument("--out", default="hydrostatic_out")
    ap.add_argument("--scene", default=str(SCENE), help="scene file (default %(default)s)")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--set", action="append", default=[], help="override passed to the run")
    args = ap.parse_args()

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    run = out / "run"
    if run.exists():
        shutil.rmtree(run)
    scene = Path(args.scene)
    cmd = [args.sph, "run", str(scene), "--out", str(run), "--quiet",
           "--set", "output.fields=[position,pressure,density,mass,id]"]
    for s in args.set:
        cmd += ["--set", s]
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))
    t0 = time.time()
    pr = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.time() - t0
    if pr.returncode != 0:
        sys.exit("run failed (exit %d): %s" % (pr.returncode, pr.stderr.strip()))
    snaps = sorted(glob.glob(str(run / (scene.stem + "_[0-9]*.h5"))))
    with h5py.File(snaps[0], "r") as f:
        text = f.attrs["scene_text"]
        text = text.decode() if isinstance(text, bytes) else str(text)
    spacing = None
    for ln in text.splitlines():
        if ln.strip().startswith("spacing:") and spacing is None:
            spacing = float(ln.split(":")[1].split("#")[0])
    en = np.genfromtxt(run / (scene.stem + "_energy.csv"), delimiter=",", names=True)
    ke_peak = en["kinetic"].max()
    ke_end = en["kinetic"][-1]

    hist = []
    for s in snaps[1:]:
        m, *_ = analyse(s, spacing)
        hist.append((m["t"], m["bottom_ratio"], m["interior_rms"], m["top"]))
    m, x, p, pex, cls = analyse(snaps[-1], spacing)

    with open(out / "hydrostatic_particles.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["x", "z", "p", "p_exact", "class"])
        for i in range(len(p)):
            w.writerow(["%.6g" % x[i, 0], "%.6g" % x[i, 1], "%.6g" % p[i], "%.6g" % pex[i],
                        cls[i]])
    with open(out / "hydrostatic_history.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "bottom_ratio", "interior_rms", "top"])
        for row in hist:
            w.writerow(["%.6g" % v for v in row])
    summary = dict(m, wall_s=wall, spacing=spacing, steps=int(en["step"][-1]),
                   kinetic_peak=ke_peak, kinetic_end=ke_end)
    with open(out / "hydrostatic_summary.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["metric", "value"])
        for k, v in summary.items():
            w.writerow([k, "%.6g" % v if isinstance(v, float) else v])

    fig, ax = plt.subplots(figsize=(6, 6))
    depth = H - x[:, 1]
    styles = [("other", "0.6", "other"), ("surface", "tab:green", "within 2h of the surface"),
              ("side", "tab:orange", "within 2h of a side wall"),
              ("floor", "tab:red", "floor layer (z < dx)"),
              ("interior", "tab:blue", "interior")]
    for c, col, lab in styles:
        sel = cls == c
        if sel.any():
            ax.scatter(p[sel], depth[sel], s=3, color=col, label=lab)
    dd = np.array([0, H])
    ax.plot(m["rho0"] * G * dd, dd, "k-", label="rho_0 g (H - z)")
    ax.invert_yaxis()
    ax.set_xlabel("pressure (Pa)")
    ax.set_ylabel("depth H - z (m)")
    ax.set_title("hydrostatic tank, t = %.1f: interior RMS %.1f %%, bottom %+.1f %%"
                 % (m["t"], 100 * m["interior_rms"], 100 * (m["bottom_ratio"] - 1)),
                 fontsize=10)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(out / "hydrostatic.png", dpi=120)

    print("hydrostatic tank (%s): %d fluid particles, %d steps, %.1f s wall"
          % (scene.name, m["n"], summary["steps"], wall))
    mgh = 2.0 * en["potential"][0]
    settled = (ke_end / ke_peak < SETTLED or ke_end / mgh < SETTLED_ABS) and m["top"] < 1.0
    print("settling: kinetic energy %.3g at the end, %.3g at its peak (ratio %.1e; %.1e of M g H): %s"
          % (ke_end, ke_peak, ke_end / ke_peak, ke_end / mgh,
             "settled" if settled else "NOT SETTLED (or blown up): the figures below mean nothing"))
    print("history (t, bottom/P, interior RMS/P): " + "; ".join(
        "%.1f %.3f %.3f" % (r[0], r[1], r[2]) for r in hist))
    print("settled top %.4f (initial depth %.2f); kernel support h = %.3f" % (m["top"], H,
                                                                            m["support"]))
    print("side-wall layer (x within dx of a wall, above the floor layer): p / exact = %.3f; "
          "%d of its particles sit on the wall plane: p / exact %.3f there, %.3f for the rest"
          % (m["side_ratio"], m["n_on_wall"], m["on_wall_ratio"], m["off_wall_ratio"]))
    print("floor corners (z < dx, within 2h of a side wall): mean p / P = %.3f"
          % m["corner_ratio"])
    print("surface band (within 2h of the top): mean p %.1f Pa, exact %.1f Pa"
          % (m["surface_mean"], m["surface_exact"]))
    print("interior mean bias (p - exact) / P = %+.4f; RMS against the settled depth %.4f"
          % (m["interior_bias"], m["interior_rms_top"]))
    print("interior pressure gradient / (rho_0 g) = %.3f (least-squares slope of p against depth)"
          % m["interior_slope"])
    print("interior RMS / P = %.4f over %d particles (target <= %.2f): %s"
          % (m["interior_rms"], m["n_interior"], TARGET_INTERIOR,
             "PASS" if m["interior_rms"] <= TARGET_INTERIOR else "MISS"))
    print("bottom value mean p / P = %.4f, error %+.4f over %d particles (exact at their "
          "heights %.4f; target within %.2f): %s"
          % (m["bottom_ratio"], m["bottom_ratio"] - 1, m["n_floor"], m["bottom_exact_ratio"],
             TARGET_BOTTOM, "PASS" if abs(m["bottom_ratio"] - 1) <= TARGET_BOTTOM else "MISS"))
    if not settled:
        sys.exit(1)


if __name__ == "__main__":
    main()
