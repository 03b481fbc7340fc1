#!/usr/bin/python3
"""2D Poiseuille flow: transient and steady velocity profiles against the series solution.

Runs drivers/scenes/poiseuille_2d.yaml (a channel of height L = 0.1 m, periodic in x,
Adami wall particles beyond y = 0 and y = L, the fluid at rest and driven by F = 8e-3 m/s^2
along x, Morris' laminar viscosity nu = 1e-3 m^2/s, so u_max = F L^2 / (8 nu) = 0.01 m/s and
Re = u_max L / nu = 1) at spacing L/N for each N of --resolutions. The scene is used as
shipped except fluid.spacing, integrator.dt (scaled with the square of the spacing from the
scene's 1.5e-3 s at N = 40, the viscous limit 0.125 h^2 / nu) and run.end_time.

Series solution (Morris, Fox & Zhu 1997, eq. 21), with y the height above the lower plate:
  u(y, t) = F y (L - y) / (2 nu)
            - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3) sin((2n+1) pi y / L) e^(-(2n+1)^2 pi^2 nu t / L^2)
(200 terms).

Definitions:
  profile      the fluid particles' x velocities averaged over each lattice row (the
               particles' rows by y), against the series at the rows' mean heights
  centre       the profile at the row(s) nearest y = L/2 against the series there; at the last
               snapshot (t = end) against the steady u_max: target within 1 %
  profile error RMS over the rows of (simulated - series), divided by u_max, at every
               snapshot; reported at the snapshots nearest t = 0.5, 1, 2 s and at the end
  shape error  the last profile's RMS difference from a x 4 y (L - y) / L^2 with a fitted
               (divided by a): how parabolic it is apart from its magnitude

Writes to --out: poiseuille_summary.csv (case,metric,value,target,pass),
poiseuille_profiles.csv (per resolution, time and row: y, u, series), poiseuille.png,
run_N/ (removed unless --keep). Prints the metrics last.
--quick: N = 20 to t = 6 s (well under a minute). --check exits 1 unless the loose bounds
the test suite asserts hold: the centre velocity grows monotonically over the snapshots to
within 5 % of the series at the end, and the shape error is below 5 %.

usage: poiseuille.py [--sph PATH] [--out DIR] [--quick] [--resolutions 20,40,80]
                     [--end-time T] [--threads 1] [--keep] [--check]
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

sys.path.insert(0, str(Path(__file__).resolve().parent))
from summary import write_summary  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
SCENE = REPO / "drivers" / "scenes" / "poiseuille_2d.yaml"
L, NU, F = 0.1, 1.0e-3, 8.0e-3
UMAX = F * L ** 2 / (8.0 * NU)
DT40 = 1.5e-3
TARGET_CENTRE = 0.01
REPORT_T = (0.5, 1.0, 2.0)


def series(y, t, terms=200):
    u = F * y * (L - y) / (2.0 * NU)
    for n in range(terms):
        k = 2 * n + 1
        u = u - 4.0 * F * L ** 2 / (NU * math.pi ** 3 * k ** 3) * np.sin(k * math.pi * y / L) \
            * math.exp(-k * k * math.pi ** 2 * NU * t / L ** 2)
    return u


def profile(path, sp):
    with h5py.File(path, "r") as f:
        t = float(f.attrs["time"])
        x = f["particles/position"][:]
        v = f["particles/velocity"][:]
        wall = f["particles/boundary"][:] != 0 if "boundary" in f["particles"] else None
    if wall is not None:
        x, v = x[~wall], v[~wall]
    rows = np.clip(np.floor(x[:, 1] / sp).astype(int), 0, int(round(L / sp)) - 1)
    nr = int(round(L / sp))
    ys = np.array([x[rows == r, 1].mean() for r in range(nr)])
    us = np.array([v[rows == r, 0].mean() for r in range(nr)])
    return t, ys, us


def run_one(args, n, out):
    sp = L / n
    dt = DT40 * (40.0 / n) ** 2
    run = out / ("run_%d" % n)
    if run.exists():
        shutil.rmtree(run)
    cmd = [args.sph, "run", str(SCENE), "--out", str(run), "--quiet",
           "--set", "fluid.spacing=%r" % sp, "--set", "integrator.dt=%r" % dt,
           "--set", "run.end_time=%r" % args.end_time]
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))
    t0 = time.time()
    pr = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.time() - t0
    if pr.returncode != 0:
        sys.exit("N = %d: run failed (exit %d): %s" % (n, pr.returncode, pr.stderr.strip()))
    snaps = sorted(glob.glob(str(run / "poiseuille_2d_[0-9]*.h5")))
    hist = []
    for s in snaps:
        t, ys, us = profile(s, sp)
        ue = series(ys, t)
        mid = np.argsort(np.abs(ys - 0.5 * L))[:2]
        hist.append(dict(t=t, y=ys, u=us, ue=ue, centre=us[mid].mean(), centre_exact=ue[mid].mean(),
                         err=math.sqrt(np.mean((us - ue) ** 2)) / UMAX))
    last = hist[-1]
    par = 4.0 * last["y"] * (L - last["y"]) / L ** 2
    a = np.sum(last["u"] * par) / np.sum(par * par)
    shape = math.sqrt(np.mean((last["u"] - a * par) ** 2)) / a
    if not args.keep:
        shutil.rmtree(run)
    return dict(n=n, spacing=sp, dt=dt, wall=wall, hist=hist, shape=shape,
                steps=int(round(args.end_time / dt)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sph", default=str(REPO / "build" / "drivers" / "sph"))
    ap.add_argument("--out", default="poiseuille_out")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--resolutions", default=None)
    ap.add_argument("--end-time", type=float, default=None)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--keep", action="store_true")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    res = args.resolutions or ("20" if args.quick else "20,40,80")
    if args.end_time is None:
        args.end_time = 6.0 if args.quick else 7.0
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rs = [run_one(args, int(n), out) for n in res.split(",")]

    rows = []
    for r in rs:
        c = "N%d" % r["n"]
        last = r["hist"][-1]
        rel = last["centre"] / UMAX - 1.0
        rows += [(c, "centre_velocity_m_per_s", last["centre"], UMAX, abs(rel) <= TARGET_CENTRE),
                 (c, "centre_velocity_rel_error", rel, TARGET_CENTRE, abs(rel) <= TARGET_CENTRE),
                 (c, "centre_velocity_vs_series_at_end", last["centre"] / last["centre_exact"] - 1,
                  TARGET_CENTRE, abs(last["centre"] / last["centre_exact"] - 1) <= TARGET_CENTRE)]
        for tr in REPORT_T:
            hs = [hh for hh in r["hist"] if abs(hh["t"] - tr) < 0.01]
            if hs:
                rows.append((c, "profile_rms_error_over_umax_t%g" % tr, hs[0]["err"], "", "true"))
        rows += [(c, "profile_rms_error_over_umax_end", last["err"], "", "true"),
                 (c, "shape_error", r["shape"], "", "true"),
                 (c, "dt", r["dt"], "", "true"),
                 (c, "steps", r["steps"], "", "true"), (c, "wall_s", r["wall"], "", "true")]
    write_summary(out / "poiseuille_summary.csv", rows)
    with open(out / "poiseuille_profiles.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["N", "t", "y", "u", "series"])
        for r in rs:
            for hh in r["hist"]:
                for y, u, ue in zip(hh["y"], hh["u"], hh["ue"]):
                    w.writerow([r["n"], "%.6g" % hh["t"], "%.6g" % y, "%.6g" % u, "%.6g" % ue])

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    r = rs[-1]
    yy = np.linspace(0, L, 200)
    for hh in r["hist"]:
        if any(abs(hh["t"] - tr) < 0.01 for tr in REPORT_T) or hh is r["hist"][-1]:
            line, = ax[0].plot(series(yy, hh["t"]), yy, "-", lw=1)
            ax[0].plot(hh["u"], hh["y"], "o", ms=3, color=line.get_color(),
                       label="t = %g s" % hh["t"])
    ax[0].set_xlabel("u (m/s)")
    ax[0].set_ylabel("y (m)")
    ax[0].set_title("N = %d: SPH (dots), Morris et al. series (lines)" % r["n"])
    ax[0].legend(fontsize=8)
    for r in rs:
        ts = [hh["t"] for hh in r["hist"]]
        ax[1].plot(ts, [hh["centre"] / UMAX for hh in r["hist"]], "o-", ms=3, label="N = %d" % r["n"])
    ts = np.linspace(0, args.end_time, 100)
    ax[1].plot(ts, [series(np.array([0.5 * L]), t)[0] / UMAX for t in ts], "k-", lw=2,
               label="series")
    ax[1].set_xlabel("t (s)")
    ax[1].set_ylabel("centre velocity / u_max")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "poiseuille.png", dpi=110)

    for r in rs:
        last = r["hist"][-1]
        print("N = %3d: dt %.3g s, %6d steps, %6.1f s; centre velocity at t = %g s "
              "%.5g m/s (u_max %.5g, %+.1f %%; series %.5g), profile RMS error %.3g u_max, "
              "shape error %.3g" % (r["n"], r["dt"], r["steps"], r["wall"], last["t"],
                                    last["centre"], UMAX, 100 * (last["centre"] / UMAX - 1),
                                    last["centre_exact"], last["err"], r["shape"]))
    if args.check:
        bad = []
        for r in rs:
            cs = [hh["centre"] for hh in r["hist"]]
            if any(b < a for a, b in zip(cs, cs[1:])):
                bad.append("N = %d: the centre velocity does not grow monotonically" % r["n"])
            ce = r["hist"][-1]["centre_exact"]
            if not abs(cs[-1] / ce - 1.0) <= 0.05:
                bad.append("N = %d: centre velocity %.4g is not within 5 %% of the series' %.4g"
                           % (r["n"], cs[-1], ce))
            if not r["shape"] < 0.05:
                bad.append("N = %d: shape error %.3g" % (r["n"], r["shape"]))
        if bad:
            sys.exit("\n".join(bad))
        print("check: the loose bounds hold")


if __name__ == "__main__":
    main()
