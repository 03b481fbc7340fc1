#!/usr/bin/python3
"""Probes in a 2D hydrostatic tank: point pressures against rho_0 g (H - z), the force on a
submerged box against Archimedes' buoyancy rho_0 g V, a gauge's level against H.

Runs a variant of drivers/scenes/hydrostatic_tank_wcsph.yaml (tank 2 x 1, depth H = 0.9,
g = 1, rho_0 = 1000, spacing 0.02, Adami wall particles, the hydrostatic start) with a box
obstacle [0.8, 1.2] x [0.3, 0.5] (V = 0.08 m^2, fully submerged) and probes:
  p15, p45, p75   point probes at x = 0.5, z = 0.15, 0.45, 0.75
  level           a gauge at x = 0.3 from z = 0.01 to 0.99
  box             the force (and moment about the box's centre) of the fluid on the box
  flow            the mass flow rate through the plane x = 1.5 (still water: none)
and reads DIR/run/hydrostatic_probes_probes.csv (probes.interval 0.02 s).

Definitions (the settled window: rows with t >= T/2, T the run's end time; the column keeps
a slow acoustic swing of a few per cent, which the window's mean averages out):
  pressure_<z>    mean p over the window / (rho_0 g (H - z)) - 1          target |.| < 2 %
  swing_<z>       (max - min) / 2 of p over the window / (rho_0 g (H - z)) reported, < 10 %
  buoyancy        mean f_z over the window / (rho_0 g V) - 1             target |.| < 2 %
  sideways        max |f_x| / (rho_0 g V) (a symmetric set-up)           target < 1e-6
  level           mean gauge level - H, m                               target |.| < s/2
  flow            max |mass flow| over the run, kg/(m s)                 target < 1e-9

Writes to --out:
  hydrostatic_probes_summary.csv   case,metric,value,target,pass
  hydrostatic_probes.png           p / exact and f_z / (rho_0 g V) against time
  run/                             the program's outputs (the probes' CSV among them)
--quick runs 1.5 s instead of 6 s (about 10 s on one core). --loose multiplies every target
by 2.5 (pressure and buoyancy within 5 %): the bounds of the ctest validation.probes_quick.
Exits 1 when a metric misses its target.

usage: probes.py --sph PATH [--out DIR] [--quick] [--loose] [--threads 1]
"""
import argparse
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
SCENE = REPO / "drivers" / "scenes" / "hydrostatic_tank_wcsph.yaml"
CASE = "hydrostatic_probes"
H, G, RHO = 0.9, 1.0, 1000.0
BOX = ((0.8, 0.3), (1.2, 0.5))
V = (BOX[1][0] - BOX[0][0]) * (BOX[1][1] - BOX[0][1])
DEPTHS = (0.15, 0.45, 0.75)
SPACING = 0.02

PROBES = """
probes:
  interval: 0.02
  list:
    - {name: p15, kind: point, point: [0.5, 0.15]}
    - {name: p45, kind: point, point: [0.5, 0.45]}
    - {name: p75, kind: point, point: [0.5, 0.75]}
    - {name: level, kind: gauge, point: [0.3, 0.01], end: [0.3, 0.99]}
    - {name: box, kind: force, obstacle: 0, point: [1.0, 0.4]}
    - {name: flow, kind: flow, point: [1.5, 0.5], normal: [1, 0]}
"""


def scene_text(end):
    s = SCENE.read_text()
    s = s.replace("name: hydrostatic_tank_wcsph", "name: " + CASE)
    s = s.replace("boundary:\n  particles: adami",
                  "boundary:\n  particles: adami\n  obstacles:\n"
                  "    - {lo: [%g, %g], hi: [%g, %g]}" % (BOX[0] + BOX[1]))
    s = s.replace("end_time: 6.0", "end_time: %g" % end)
    assert "obstacles" in s and ("end_time: %g" % end) in s
    return s + PROBES


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sph", default=str(REPO / "build" / "drivers" / "sph"))
    ap.add_argument("--out", default="probes_out")
    ap.add_argument("--quick", action="store_true", help="1.5 s instead of 6 s")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--loose", action="store_true", help="every target x 2.5")
    a = ap.parse_args()
    k = 2.5 if a.loose else 1.0
    end = 1.5 if a.quick else 6.0
    out = Path(a.out)
    run_dir = out / "run"
    if run_dir.exists():
        shutil.rmtree(run_dir)
    out.mkdir(parents=True, exist_ok=True)
    scene = out / (CASE + ".yaml")
    scene.write_text(scene_text(end))
    env = dict(os.environ, OMP_NUM_THREADS=str(a.threads))
    t0 = time.time()
    subprocess.run([a.sph, "run", str(scene), "--out", str(run_dir), "--quiet",
                    "--set", "output.interval=%g" % end], check=True, env=env)
    wall = time.time() - t0

    col = read_probes(run_dir / (CASE + "_probes.csv"))
    t = col["time"]
    win = t >= 0.5 * end
    b = RHO * G * V
    metrics = []  # (metric, value, target, pass)
    for z in DEPTHS:
        name = "p%02d" % round(100 * z)
        exact = RHO * G * (H - z)
        p = col[name + ".pressure[Pa]"][win]
        dev = p.mean() / exact - 1.0
        metrics.append(("pressure_z%.2f" % z, dev, 0.02 * k, abs(dev) < 0.02 * k))
        swing = 0.5 * (p.max() - p.min()) / exact
        metrics.append(("swing_z%.2f" % z, swing, 0.10 * k, swing < 0.10 * k))
    fy = col["box.fy[N/m]"]
    dev = fy[win].mean() / b - 1.0
    metrics.append(("buoyancy", dev, 0.02 * k, abs(dev) < 0.02 * k))
    side = np.abs(col["box.fx[N/m]"]).max() / b
    metrics.append(("sideways", side, 1e-6 * k, side < 1e-6 * k))
    lv = col["level.level[m]"][win].mean() - H
    metrics.append(("level", lv, 0.5 * SPACING * k, abs(lv) < 0.5 * SPACING * k))
    q = np.abs(col["flow.mass_flow[kg/(m s)]"]).max()
    metrics.append(("flow", q, 1e-9 * k, q < 1e-9 * k))

    write_summary(out / (CASE + "_summary.csv"),
                  [(CASE, m, float(v), float(tg), bool(ok)) for m, v, tg, ok in metrics])

    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for z in DEPTHS:
        name = "p%02d" % round(100 * z)
        ax[0].plot(t, col[name + ".pressure[Pa]"] / (RHO * G * (H - z)), label="z = %.2f" % z)
    ax[1].plot(t, fy / b, color="k", label="f_z / (rho g V)")
    for k in ax:
        k.axhspan(0.98, 1.02, color="0.9", label="2 %")
        k.axvline(0.5 * end, color="0.6", ls="--")
        k.legend(loc="lower right", fontsize=8)
        k.set_ylim(0.9, 1.1)
    ax[0].set_ylabel("p / rho g (H - z)")
    ax[1].set_ylabel("buoyancy ratio")
    ax[1].set_xlabel("t [s]")
    ax[0].set_title("probes in the hydrostatic tank (mean over the dashed line's right)")
    fig.tight_layout()
    fig.savefig(out / (CASE + ".png"), dpi=110)

    print("%s: %.1f s simulated, %d rows, %.0f s wall, %d thread(s)"
          % (CASE, end, len(t), wall, a.threads))
    for m, v, tg, ok in metrics:
        print("  %-16s %12.4g   target %-8g %s" % (m, v, tg, "pass" if ok else "MISS"))
    return 0 if all(ok for *_, ok in metrics) else 1


if __name__ == "__main__":
    sys.exit(main())
