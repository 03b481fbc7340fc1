#!/usr/bin/python3
"""A submerged cylinder at rest: the fluid's force on it against Archimedes' buoyancy.

Runs drivers/scenes/cylinder_in_tank_2d.yaml (a disc of radius r = 0.05 m centred 0.12 m
above the floor of a 0.4 m x 0.3 m tank of water 0.25 m deep, weakly-compressible scheme,
Adami wall particles for the tank and the disc, the hydrostatic start) and reads its probes
(DIR/run/cylinder_in_tank_2d_probes.csv): `disc`, the force and moment of the fluid on the
disc's wall particles (boundary.solids.0), and `floor`, the pressure at (0.05, 0.0025).

Definitions (the settled window: rows with t >= T/2, T the run's end time):
  buoyancy     mean f_y / (rho_0 g pi r^2) - 1                        target |.| < 2 %
  sideways     max |f_x| / (rho_0 g pi r^2) over the window (a symmetric set-up: spurious
               currents)                                               target < 1 %
  moment       max |m_z| / (rho_0 g pi r^2 r) over the window           target < 1 %
  pressure     mean p_floor / (rho_0 g (0.25 - 0.0025)) - 1            target |.| < 2 %
  excluded     lattice points left out for the disc x s^2 / (pi r^2) - 1 (reported: the
               disc the lattice sees)
  buoyancy_lattice  mean f_y / (rho_0 g x that lattice area) - 1 (reported: the force
               against the volume the discrete solid displaces)

Writes to --out:
  cylinder_summary.csv   case,metric,value,target,pass
  cylinder.png           f_y / buoyancy and p / rho g h against time
  run/                   the program's outputs
--quick: spacing 0.01 and 1 s (about half a minute on one core); the full run: the
scene's spacing 0.005 and 2 s. --loose multiplies the 2 % targets by 2.5. Exits 1 when a
metric misses its target.

usage: cylinder.py [--sph PATH] [--out DIR] [--quick] [--loose] [--threads 1] [--analyse-only]
"""
import argparse
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from summary import read_probes, write_summary  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
SCENE = REPO / "drivers" / "scenes" / "cylinder_in_tank_2d.yaml"
CASE = "cylinder"
RHO, G, R, DEPTH, PROBE_Z = 1000.0, 9.81, 0.05, 0.25, 0.0025
CENTRE = (0.2, 0.12)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sph", default=str(REPO / "build" / "drivers" / "sph"))
    ap.add_argument("--out", default="cylinder_out")
    ap.add_argument("--quick", action="store_true", help="spacing 0.01, 1 s")
    ap.add_argument("--loose", action="store_true", help="the 2 % targets x 2.5")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--analyse-only", action="store_true",
                    help="read DIR/run of an earlier run instead of running again")
    a = ap.parse_args()
    k = 2.5 if a.loose else 1.0
    spacing, end = (0.01, 1.0) if a.quick else (0.005, 2.0)
    out = Path(a.out)
    run_dir = out / "run"
    t0 = time.time()
    if not a.analyse_only:
        if run_dir.exists():
            shutil.rmtree(run_dir)
        out.mkdir(parents=True, exist_ok=True)
        env = dict(os.environ, OMP_NUM_THREADS=str(a.threads))
        subprocess.run([a.sph, "run", str(SCENE), "--out", str(run_dir), "--quiet",
                        "--set", "fluid.spacing=%g" % spacing, "--set", "run.end_time=%g" % end,
                        "--set", "output.interval=%g" % end], check=True, env=env)
    wall = time.time() - t0

    col = read_probes(run_dir / "cylinder_in_tank_2d_probes.csv")
    t = col["time"]
    win = t >= 0.5 * end
    b = RHO * G * math.pi * R * R
    fy, fx, mz = col["disc.fy[N/m]"], col["disc.fx[N/m]"], col["disc.mz[N]"]
    p = col["floor.pressure[Pa]"]
    p_exact = RHO * G * (DEPTH - PROBE_Z)
    # the lattice points of the block inside the disc (the block's lattice: x fastest)
    nx, ny = round(0.4 / spacing), round(DEPTH / spacing)
    xs = (np.arange(nx) + 0.5) * spacing
    ys = (np.arange(ny) + 0.5) * spacing
    gx, gy = np.meshgrid(xs, ys)
    inside = int(np.count_nonzero((gx - CENTRE[0]) ** 2 + (gy - CENTRE[1]) ** 2 <= R * R))
    metrics = []  # (metric, value, target, pass)
    dev = fy[win].mean() / b - 1.0
    metrics.append(("buoyancy", dev, 0.02 * k, abs(dev) < 0.02 * k))
    side = np.abs(fx[win]).max() / b
    metrics.append(("sideways", side, 0.01, side < 0.01))
    mom = np.abs(mz[win]).max() / (b * R)
    metrics.append(("moment", mom, 0.01, mom < 0.01))
    dev_p = p[win].mean() / p_exact - 1.0
    metrics.append(("pressure", dev_p, 0.02 * k, abs(dev_p) < 0.02 * k))
    excl = inside * spacing * spacing / (math.pi * R * R) - 1.0
    metrics.append(("excluded", excl, float("nan"), True))
    dev_l = fy[win].mean() / (RHO * G * inside * spacing * spacing) - 1.0
    metrics.append(("buoyancy_lattice", dev_l, float("nan"), True))

    write_summary(out / (CASE + "_summary.csv"),
                  [(CASE, m, float(v), float(tg), bool(ok)) for m, v, tg, ok in metrics])

    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax[0].plot(t, fy / b, color="k", label="f_y / (rho g pi r^2)")
    ax[1].plot(t, p / p_exact, color="C0", label="p floor / (rho g h)")
    for x in ax:
        x.axhspan(0.98, 1.02, color="0.9", label="2 %")
        x.axvline(0.5 * end, color="0.6", ls="--")
        x.legend(loc="lower right", fontsize=8)
        x.set_ylim(0.9, 1.1)
    ax[0].set_ylabel("buoyancy ratio")
    ax[1].set_ylabel("pressure ratio")
    ax[1].set_xlabel("t [s]")
    ax[0].set_title("submerged cylinder at spacing %g m (mean right of the dashed line)"
                    % spacing)
    fig.tight_layout()
    fig.savefig(out / (CASE + ".png"), dpi=110)

    print("%s: spacing %g m, %.1f s simulated, %d rows, %.0f s wall, %d thread(s)"
          % (CASE, spacing, end, len(t), wall, a.threads))
    for m, v, tg, ok in metrics:
        print("  %-16s %12.4g   target %-8s %s" % (m, v, "-" if math.isnan(tg) else "%g" % tg,
                                                     "pass" if ok else "MISS"))
    return 0 if all(ok for *_, ok in metrics) else 1


if __name__ == "__main__":
    sys.exit(main())
