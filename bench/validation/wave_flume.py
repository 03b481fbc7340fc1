#!/usr/bin/python3
"""A piston wave maker in a 2D flume: the wave height at a gauge against Biesel's theory.

Runs drivers/scenes/wave_flume_2d.yaml (still water h = 0.3 m, a piston of stroke
S = 2 x 0.02 m at 1 Hz, boundary.motions) and reads the gauge `g1` 2.8 m from the piston
(DIR/run/wave_flume_2d_probes.csv: the free-surface level along a vertical line).

Linear piston wave-maker theory (Biesel 1951; Dean & Dalrymple, Water Wave Mechanics, 6.3):
  omega^2 = g k tanh(k h)                          (dispersion, solved by Newton)
  H / S   = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh)    (far-field height per stroke)
The waves travel at the group speed c_g = (omega/k) (1 + 2kh / sinh 2kh) / 2; the window
starts two periods after the front (at the gauge's distance / c_g) has passed and ends at
the end of the run, before the far wall's reflection returns (at (2 L - x_g - x_p) / c_g).

Definitions:
  height       mean over the window's whole periods of (max - min) of the level, against
               Biesel's H                                              target |. - 1| < 5 %
  period       mean zero up-crossing period of the level against 1/f   target |. - 1| < 2 %
  mean_level   mean level in the window minus h, over H (reported: set-down and mass)

Writes to --out:
  wave_flume_summary.csv   case,metric,value,target,pass
  wave_flume.png           the level at the gauge against time, the window, Biesel's +-H/2
  run/                     the program's outputs
--quick: the scene as shipped (spacing 0.03 m, 10 particles over the depth; 100 s of CPU);
the full run: spacing 0.02 m (15 particles over the depth; 520 s of CPU). --loose
multiplies the targets by 2.5 (the ctest validation.wave_flume_quick). Exits 1 when a metric misses.

usage: wave_flume.py [--sph PATH] [--out DIR] [--quick] [--loose] [--threads 2] [--analyse-only]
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
SCENE = REPO / "drivers" / "scenes" / "wave_flume_2d.yaml"
CASE = "wave_flume"
G, DEPTH, AMPLITUDE, FREQ = 9.81, 0.3, 0.02, 1.0
X_PISTON, X_GAUGE, LENGTH = 0.18, 3.0, 6.2


def wavenumber(omega, h, g=G):
    """k of omega^2 = g k tanh(k h), by Newton from the deep-water guess."""
    k = max(omega * omega / g, omega / math.sqrt(g * h))
    for _ in range(100):
        f = g * k * math.tanh(k * h) - omega * omega
        df = g * math.tanh(k * h) + g * k * h / math.cosh(k * h) ** 2
        step = f / df
        k -= step
        if abs(step) < 1e-14 * k:
            break
    return k


def biesel_ratio(kh):
    """H / S of a piston wave maker (linear theory)."""
    return 2.0 * (math.cosh(2 * kh) - 1.0) / (math.sinh(2 * kh) + 2 * kh)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sph", default=str(REPO / "build" / "drivers" / "sph"))
    ap.add_argument("--out", default="wave_flume_out")
    ap.add_argument("--quick", action="store_true", help="spacing 0.03 (the scene as shipped)")
    ap.add_argument("--loose", action="store_true", help="the targets x 2.5 (the ctest)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--analyse-only", action="store_true",
                    help="read DIR/run of an earlier run instead of running again")
    a = ap.parse_args()
    loose = 2.5 if a.loose else 1.0
    spacing = 0.03 if a.quick else 0.02
    dt = 9.0e-4 * spacing / 0.03
    out = Path(a.out)
    run_dir = out / "run"
    t0 = time.time()
    if not a.analyse_only:
        if run_dir.exists():
            shutil.rmtree(run_dir)
        out.mkdir(parents=True, exist_ok=True)
        env = dict(os.environ, OMP_NUM_THREADS=str(a.threads))
        subprocess.run([a.sph, "run", str(SCENE), "--out", str(run_dir), "--quiet",
                        "--set", "fluid.spacing=%g" % spacing, "--set", "integrator.dt=%g" % dt,
                        "--set", "output.interval=9"], check=True, env=env)
    wall = time.time() - t0

    col = read_probes(run_dir / "wave_flume_2d_probes.csv")
    t, level = col["time"], col["g1.level[m]"]
    eta = level - DEPTH

    omega = 2 * math.pi * FREQ
    k = wavenumber(omega, DEPTH)
    kh = k * DEPTH
    stroke = 2 * AMPLITUDE
    h_theory = biesel_ratio(kh) * stroke
    cg = 0.5 * omega / k * (1.0 + 2 * kh / math.sinh(2 * kh))
    period = 1.0 / FREQ
    t_front = (X_GAUGE - X_PISTON) / cg
    t_start = t_front + 2 * period
    t_reflect = (2 * LENGTH - X_GAUGE - X_PISTON) / cg
    t_end = min(t[-1], t_reflect)
    nper = int((t_end - t_start) / period)
    heights = []
    for i in range(nper):
        w = (t >= t_start + i * period) & (t < t_start + (i + 1) * period)
        heights.append(eta[w].max() - eta[w].min())
    h_sph = float(np.mean(heights)) if heights else float("nan")
    win = (t >= t_start) & (t < t_start + nper * period)
    # zero up-crossings of eta - mean, linearly interpolated
    e = eta[win] - eta[win].mean()
    tw = t[win]
    ups = [tw[i] - e[i] * (tw[i + 1] - tw[i]) / (e[i + 1] - e[i])
           for i in range(len(e) - 1) if e[i] < 0.0 <= e[i + 1]]
    per = float(np.mean(np.diff(ups))) if len(ups) > 1 else float("nan")
    metrics = []
    r = h_sph / h_theory
    metrics.append(("height", r, 0.05 * loose, abs(r - 1.0) < 0.05 * loose))
    rp = per / period
    metrics.append(("period", rp, 0.02 * loose, abs(rp - 1.0) < 0.02 * loose))
    ml = float(eta[win].mean()) / h_theory
    metrics.append(("mean_level", ml, float("nan"), True))
    metrics.append(("biesel_H_over_S", biesel_ratio(kh), float("nan"), True))
    metrics.append(("kh", kh, float("nan"), True))
    write_summary(out / (CASE + "_summary.csv"),
                  [(CASE, m, float(v), float(tg), bool(ok)) for m, v, tg, ok in metrics])

    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(t, eta * 100, color="k", lw=1, label="SPH, gauge at x = %.1f m" % X_GAUGE)
    ax.axhline(50 * h_theory, color="C3", ls="--", label="Biesel +-H/2 = %.2f cm" % (50 * h_theory))
    ax.axhline(-50 * h_theory, color="C3", ls="--")
    ax.axvspan(t_start, t_start + nper * period, color="0.9", label="window (%d periods)" % nper)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("surface elevation [cm]")
    ax.set_title("piston wave maker, h = %g m, S = %g m, f = %g Hz, spacing %g m: "
                 "H / H_Biesel = %.3f" % (DEPTH, stroke, FREQ, spacing, r), fontsize=9)
    ax.legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    fig.savefig(out / (CASE + ".png"), dpi=110)

    print("%s: spacing %g m, kh = %.3f, H_Biesel = %.4f m, window %.2f-%.2f s, %.0f s wall, "
          "%d thread(s)" % (CASE, spacing, kh, h_theory, t_start, t_start + nper * period,
                            wall, a.threads))
    for m, v, tg, ok in metrics:
        print("  %-16s %12.4g   target %-8s %s" % (m, v, "-" if math.isnan(tg) else "%g" % tg,
                                                     "pass" if ok else "MISS"))
    return 0 if all(ok for *_, ok in metrics) else 1


if __name__ == "__main__":
    sys.exit(main())
