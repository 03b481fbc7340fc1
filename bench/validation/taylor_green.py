#!/usr/bin/python3
"""2D Taylor-Green vortex: kinetic-energy decay and velocity error against the exact solution.

Runs drivers/scenes/taylor_green_2d.yaml (a unit box periodic in x and y, U = 1 m/s,
Re = U L / nu = 100 with Morris' laminar viscosity, the weakly-compressible scheme) at
spacing L/N for each N of --resolutions. The scene is used as shipped except
fluid.spacing, integrator.dt (scaled with the spacing from the scene's 5e-4 s at N = 50, so
the acoustic CFL number stays 0.17), run.end_time and output.interval (end / 10).

Exact solution (Taylor & Green 1937), b = 8 pi^2 nu / L^2:
  u = -U e^(-b t) cos(2 pi x / L) sin(2 pi y / L),  v = U e^(-b t) sin(2 pi x / L) cos(2 pi y / L)
  kinetic energy E(t) = E(0) e^(-2 b t)

Definitions:
  decay rate        -slope of the least-squares line of ln E against t over the energy log,
                    t >= end / 10 (the start-up of the weakly-compressible run left out);
                    target: within 2 % of 2 b = 16 pi^2 nu / L^2
  early decay rate  the same over 0 < t <= 0.1 s, before the lattice disorders
  velocity L2 error sqrt(mean |v - v_exact|^2) / (U e^(-b t)) over the particles at the
                    last snapshot
  mode amplitude    the last snapshot's velocity projected on the exact mode, / U e^(-b t)
  observed order    least-squares slope of ln(L2 error) against ln(spacing) (target >= 1)

Writes to --out: taylor_green_summary.csv (case,metric,value,target,pass),
taylor_green_history.csv (per resolution and log line: t, E/E(0), exact), taylor_green.png,
run_N/ (the program's outputs, removed unless --keep). Prints the metrics last.
--quick: N = 20, 30, 40 to t = 0.3 s (well under a minute). --check exits 1 unless the
loose bounds the test suite asserts hold: every early decay rate within 10 % of the exact
one and every decay rate over the run within 10 % of it (the shipped scene shifts its
particles; without the shifting the lattice disorders and the run's rate is 1.7 to 3 times
the exact one: docs/RESULTS.md), and the finest run's velocity L2 error below the
coarsest's.

--set KEY=VALUE (repeatable) passes a scene key to every run (a variant, e.g.
scheme.shifting=none, the scene without shifting); --name NAME names the output files in
place of taylor_green.

usage: taylor_green.py [--sph PATH] [--out DIR] [--quick] [--resolutions 25,50,100]
                       [--end-time T] [--threads 1] [--keep] [--check]
                       [--set KEY=VALUE ...] [--name NAME]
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
SCENE = REPO / "drivers" / "scenes" / "taylor_green_2d.yaml"
L, U, NU = 1.0, 1.0, 0.01
DT50 = 5.0e-4
B = 8.0 * math.pi ** 2 * NU / L ** 2
TARGET_RATE = 0.02
EARLY = 0.1  # s: the early decay rate's window, before the lattice disorders
TARGET_ORDER = 1.0


def exact(x, t):
    k = 2.0 * math.pi / L
    a = U * math.exp(-B * t)
    return np.stack([-a * np.cos(k * x[:, 0]) * np.sin(k * x[:, 1]),
                     a * np.sin(k * x[:, 0]) * np.cos(k * x[:, 1])], axis=1)


def run_one(args, n, out):
    sp = L / n
    run = out / ("run_%d" % n)
    if run.exists():
        shutil.rmtree(run)
    cmd = [args.sph, "run", str(SCENE), "--out", str(run), "--quiet",
           "--set", "fluid.spacing=%r" % sp, "--set", "integrator.dt=%r" % (DT50 * 50.0 / n),
           "--set", "run.end_time=%r" % args.end_time,
           "--set", "output.interval=%r" % (args.end_time / 10.0)]
    for kv in args.set:
        cmd += ["--set", kv]
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))
    t0 = time.time()
    pr = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.time() - t0
    if pr.returncode != 0:
        sys.exit("N = %d: run failed (exit %d): %s" % (n, pr.returncode, pr.stderr.strip()))
    en = np.genfromtxt(run / "taylor_green_2d_energy.csv", delimiter=",", names=True)
    t, ke = en["time"], en["kinetic"]
    fit = t >= args.end_time / 10.0
    rate = -np.polyfit(t[fit], np.log(ke[fit]), 1)[0]
    early = (t > 0.0) & (t <= EARLY)
    rate_early = -np.polyfit(t[early], np.log(ke[early]), 1)[0]
    snaps = sorted(glob.glob(str(run / "taylor_green_2d_[0-9]*.h5")))
    with h5py.File(snaps[-1], "r") as f:
        tl = float(f.attrs["time"])
        x = f["particles/position"][:]
        v = f["particles/velocity"][:]
    ve = exact(x, tl)
    amp = U * math.exp(-B * tl)
    l2 = math.sqrt(np.mean(np.sum((v - ve) ** 2, axis=1))) / amp
    proj = np.sum(v * ve) / np.sum(ve * ve)
    shape = math.sqrt(np.mean(np.sum((v - proj * ve) ** 2, axis=1))) / (proj * amp)
    rises = int(np.sum(np.diff(ke) > 1e-12 * ke[0]))
    if not args.keep:
        shutil.rmtree(run)
    return dict(n=n, spacing=sp, particles=len(x), steps=int(en["step"][-1]),
                wall=wall, rate=rate, rate_early=rate_early, l2=l2, amplitude=proj, shape=shape, rises=rises,
                t=t, ke=ke / ke[0], t_last=tl)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sph", default=str(REPO / "build" / "drivers" / "sph"))
    ap.add_argument("--out", default="taylor_green_out")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--resolutions", default=None)
    ap.add_argument("--end-time", type=float, default=None)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--keep", action="store_true")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a scene key for every run (repeatable), e.g. scheme.shifting=sun2017")
    ap.add_argument("--name", default="taylor_green",
                    help="stem of the output files (NAME_summary.csv, NAME_history.csv, NAME.png)")
    args = ap.parse_args()
    res = args.resolutions or ("20,30,40" if args.quick else "25,50,100")
    if args.end_time is None:
        args.end_time = 0.3 if args.quick else 1.0
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rs = [run_one(args, int(n), out) for n in res.split(",")]

    rate_exact = 2.0 * B
    rows = []
    for r in rs:
        c = "N%d" % r["n"]
        rel = r["rate"] / rate_exact - 1.0
        rows += [(c, "ke_decay_rate_1_per_s", r["rate"], rate_exact, abs(rel) <= TARGET_RATE),
                 (c, "ke_decay_rate_rel_error", rel, TARGET_RATE, abs(rel) <= TARGET_RATE),
                 (c, "ke_decay_rate_early_1_per_s", r["rate_early"], rate_exact,
                  abs(r["rate_early"] / rate_exact - 1.0) <= TARGET_RATE),
                 (c, "velocity_l2_error", r["l2"], "", ""),
                 (c, "mode_amplitude_over_exact", r["amplitude"], 1.0, ""),
                 (c, "mode_shape_error", r["shape"], "", ""),
                 (c, "particles", r["particles"], "", ""), (c, "steps", r["steps"], "", ""),
                 (c, "wall_s", r["wall"], "", "")]
    order = float("nan")
    if len(rs) >= 2:
        order = np.polyfit(np.log([r["spacing"] for r in rs]), np.log([r["l2"] for r in rs]), 1)[0]
        rows.append(("all", "velocity_l2_observed_order", order, TARGET_ORDER,
                     order >= TARGET_ORDER))
    # the per-resolution L2 error passes when it is below the coarser resolution's
    fixed = []
    prev = None
    for row in rows:
        if row[1] == "velocity_l2_error":
            row = (row[0], row[1], row[2], "below the coarser run's",
                   prev is None or row[2] < prev)
            prev = row[2]
        elif row[4] == "":
            row = (row[0], row[1], row[2], row[3], "true")
        fixed.append(row)
    write_summary(out / (args.name + "_summary.csv"), fixed)
    with open(out / (args.name + "_history.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["N", "t", "ke_over_ke0", "exact"])
        for r in rs:
            for tt, k in zip(r["t"][::10], r["ke"][::10]):
                w.writerow([r["n"], "%.6g" % tt, "%.6g" % k, "%.6g" % math.exp(-2 * B * tt)])

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    tt = np.linspace(0, args.end_time, 100)
    ax[0].semilogy(tt, np.exp(-2 * B * tt), "k-", lw=2, label="exact, Re = 100")
    for r in rs:
        ax[0].semilogy(r["t"], r["ke"], label="N = %d (rate %.3g, exact %.3g)"
                       % (r["n"], r["rate"], rate_exact))
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel("E / E(0)")
    ax[0].set_title("Taylor-Green kinetic energy")
    ax[0].legend(fontsize=8)
    sps = np.array([r["spacing"] for r in rs])
    ax[1].loglog(sps, [r["l2"] for r in rs], "o-", label="velocity L2 error (order %.2f)" % order)
    ax[1].loglog(sps, rs[0]["l2"] * sps / sps[0], "k--", label="first order")
    ax[1].set_xlabel("spacing (m)")
    ax[1].set_ylabel("L2 error / U e^(-bt) at t = %.3g s" % rs[-1]["t_last"])
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / (args.name + ".png"), dpi=110)

    for r in rs:
        print("N = %3d: %5d particles, %5d steps, %6.1f s; KE decay rate %.4g /s (exact %.4g, "
              "%+.1f %%; %.4g over t <= %g s), velocity L2 error %.4g, mode amplitude %.3g of "
              "exact, shape error %.3g"
              % (r["n"], r["particles"], r["steps"], r["wall"], r["rate"], rate_exact,
                 100 * (r["rate"] / rate_exact - 1), r["rate_early"], EARLY, r["l2"],
                 r["amplitude"], r["shape"]))
    print("observed order of the velocity L2 error: %.3f" % order)
    if args.check:
        bad = []
        for r in rs:
            q = r["rate"] / rate_exact
            if not abs(q - 1.0) <= 0.10:
                bad.append("N = %d: decay rate %.3g is not within 10 %% of %.3g"
                           % (r["n"], r["rate"], rate_exact))
            if not abs(r["rate_early"] / rate_exact - 1.0) <= 0.10:
                bad.append("N = %d: early decay rate %.3g is not within 10 %% of %.3g"
                           % (r["n"], r["rate_early"], rate_exact))
        if not rs[-1]["l2"] < rs[0]["l2"]:
            bad.append("the finest run's velocity L2 error %.3g is not below the coarsest's %.3g"
                       % (rs[-1]["l2"], rs[0]["l2"]))
        if bad:
            sys.exit("\n".join(bad))
        print("check: the loose bounds hold")

if __name__ == "__main__":
    main()
